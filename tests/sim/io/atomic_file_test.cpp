// Files that appear whole or not at all: a part file until the write ends, renamed then; a failed write
// leaves nothing, and an existing file is replaced only at the end.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/io/atomic_file.hpp"
#include "support/command.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST(AtomicFile, AWholeWriteAppearsUnderItsNameAndLeavesNoPart) {
    const fs::path dir = test::freshTempDir("atomic", "whole");
    fs::create_directories(dir);
    const fs::path f = dir / "a.txt";
    EXPECT_EQ(writeFileAtomically(f, [](std::FILE* fp) { return std::fputs("hello", fp) >= 0; }), "");
    EXPECT_EQ(read(f), "hello");
    EXPECT_FALSE(fs::exists(dir / "a.txt.part"));
    fs::remove_all(dir);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoPart) {
    const fs::path dir = test::freshTempDir("atomic", "failed");
    fs::create_directories(dir);
    const fs::path f = dir / "a.txt";
    std::ofstream(f) << "old";
    const std::string err = writeFileAtomically(f, [](std::FILE* fp) {
        std::fputs("half", fp);
        return false;  // the body says a write failed
    });
    EXPECT_THAT(err, ::testing::HasSubstr("cannot write " + f.string()));
    EXPECT_EQ(read(f), "old") << "the old file stays until a whole new one is ready";
    EXPECT_FALSE(fs::exists(dir / "a.txt.part"));
    fs::remove_all(dir);
}

TEST(AtomicFile, APartFileIsRenamedOnlyAtCommitAndRemovedOnDiscard) {
    const fs::path dir = test::freshTempDir("atomic", "part");
    fs::create_directories(dir);
    {
        PartFile p;
        ASSERT_EQ(p.open(dir / "s.csv"), "");
        std::fputs("row\n", p.get());
        EXPECT_TRUE(fs::exists(dir / "s.csv.part"));
        EXPECT_FALSE(fs::exists(dir / "s.csv")) << "not under its name while it is written";
        EXPECT_EQ(p.commit(), "");
    }
    EXPECT_EQ(read(dir / "s.csv"), "row\n");
    EXPECT_FALSE(fs::exists(dir / "s.csv.part"));
    {
        PartFile p;
        ASSERT_EQ(p.open(dir / "t.csv"), "");
        std::fputs("x", p.get());
    }  // neither committed nor discarded: the destructor removes the part
    EXPECT_FALSE(fs::exists(dir / "t.csv.part"));
    EXPECT_FALSE(fs::exists(dir / "t.csv"));
    PartFile bad;
    EXPECT_THAT(bad.open(dir / "no" / "such" / "u.csv"), ::testing::HasSubstr("cannot write"));
    fs::remove_all(dir);
}
