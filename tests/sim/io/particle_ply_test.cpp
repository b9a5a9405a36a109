// The particle export: binary little-endian PLY with the agreed header, one row per particle in id
// order (the initial order, stable across frames whatever the cell sort did), x y z vx vy vz density
// pressure as floats.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/io/particle_ply.hpp"
#include "sim/scene/scene.hpp"
#include "support/command.hpp"
#include "support/sim_support.hpp"

using namespace sph;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(ParticlePly, RowsAreTheParticlesInIdOrderUnderTheAgreedHeader) {
    const fs::path dir = test::freshTempDir("ply", "rows");
    fs::create_directories(dir);
    Solver s(test::shippedScene("hydrostatic", {"spacing=0.02", "h=0.03"}).setup());
    s.advance(0.05);  // a few steps: the arrays are in cell order, not id order
    ASSERT_EQ(writeParticlesPly(dir / "p.ply", s), "");
    std::ifstream in(dir / "p.ply", std::ios::binary);
    std::stringstream all;
    all << in.rdbuf();
    const std::string bytes = all.str();
    const std::size_t end = bytes.find("end_header\n");
    ASSERT_NE(end, std::string::npos);
    const std::string header = bytes.substr(0, end);
    EXPECT_THAT(header, HasSubstr("format binary_little_endian 1.0"));
    EXPECT_THAT(header, HasSubstr("element vertex " + std::to_string(s.state().size())));
    EXPECT_THAT(header, HasSubstr("property float x\nproperty float y\nproperty float z\nproperty float vx\nproperty float vy\n"
                                  "property float vz\nproperty float density\nproperty float pressure"));
    EXPECT_THAT(header, HasSubstr("comment time_s 0.05"));
    const std::size_t n = s.state().size();
    ASSERT_EQ(bytes.size() - end - 11, n * 8 * sizeof(float)) << "8 floats a row, nothing more";
    const char* data = bytes.data() + end + 11;
    const ParticleState& st = s.state();
    bool cellOrder = false;
    for (std::size_t i = 0; i < n; ++i) {
        cellOrder = cellOrder || st.id[i] != i;
        float row[8];
        std::memcpy(row, data + st.id[i] * 8 * sizeof(float), sizeof row);
        ASSERT_EQ(row[0], st.position[i].x) << "particle id " << st.id[i];
        ASSERT_EQ(row[2], st.position[i].z);
        ASSERT_EQ(row[5], st.velocity[i].z);
        ASSERT_EQ(row[6], st.density[i]);
        ASSERT_EQ(row[7], st.pressure[i]);
    }
    EXPECT_TRUE(cellOrder) << "the check needs a state whose arrays are not in id order";
    EXPECT_FALSE(fs::exists(dir / "p.ply.part"));
    fs::remove_all(dir);
}

// Before the first splash the foam effect has no diffuse particles: the export is the header alone
// (element vertex 0), not an error (the ASan + UBSan build once stopped here: fwrite was given an empty
// vector's null data()).
TEST(ParticlePly, ADiffuseExportWithNoFoamYetIsTheHeaderAlone) {
    const fs::path dir = test::freshTempDir("ply", "diffuse-empty");
    fs::create_directories(dir);
    Solver s(test::shippedScene("splash").setup());
    ASSERT_NE(s.observer(Effect::Foam), nullptr) << "splash lists foam";
    ASSERT_EQ(writeDiffusePly(dir / "d.ply", s), "");
    std::ifstream in(dir / "d.ply", std::ios::binary);
    std::stringstream all;
    all << in.rdbuf();
    const std::string bytes = all.str();
    EXPECT_THAT(bytes, HasSubstr("element vertex 0\n"));
    EXPECT_EQ(bytes.size(), bytes.find("end_header\n") + 11) << "nothing after the header";
    EXPECT_FALSE(fs::exists(dir / "d.ply.part"));
    fs::remove_all(dir);
}
