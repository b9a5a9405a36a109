// `sphdemo study validation`: the committed docs/validation.md is what a fresh quick run writes (the
// page never drifts from the code), and --only runs one check or names the ones there are.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/cli_support.hpp"

namespace fs = std::filesystem;
using namespace sph::test;
using ::testing::HasSubstr;
using ::testing::Not;

// The quick form is the page's: its figures are deterministic (the solver's results are the same for
// any thread count), so a fresh run must give the committed bytes. Regenerate after a change that
// moves a figure: sphdemo study validation --quick --out docs (and commit the plots with it).
TEST(Validation, TheCommittedPageMatchesAFreshQuickRun) {
    const fs::path dir = tempDir("validation_quick");
    const Result r = run("study validation --quick --no-plots --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("claims hold"));
    const std::string fresh = slurp(dir / "validation.md"), committed = slurp(fs::path(SPHDEMO_SOURCE_DIR) / "docs" / "validation.md");
    ASSERT_FALSE(fresh.empty());
    EXPECT_EQ(fresh, committed) << "docs/validation.md is stale: regenerate it with `sphdemo study validation --quick --out docs`\n" << r.output;
    for (const char* dat : {"martin_moyce.dat", "slosh.dat"}) EXPECT_GT(slurp(dir / "validation" / dat).size(), 20u) << dat;
    for (const auto& e : fs::recursive_directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part") << e.path();
    if (!HasFailure()) fs::remove_all(dir);
}

TEST(Validation, OnlyRunsTheNamedCheckAndNamesTheChecksForAnUnknownOne) {
    const fs::path dir = tempDir("validation_only");
    const Result one = run("study validation --only thin_wall --no-plots --out " + dir.string());
    ASSERT_EQ(one.code, 0) << one.output;
    EXPECT_THAT(one.output, HasSubstr("1 of 1 claims hold"));
    EXPECT_THAT(slurp(dir / "validation.md"), HasSubstr("| `thin_wall` |"));
    EXPECT_THAT(slurp(dir / "validation.md"), Not(HasSubstr("`hydrostatic`")));
    const Result none = run("study validation --only nosuch --no-plots --out " + dir.string());
    EXPECT_EQ(none.code, 2);
    EXPECT_THAT(none.output, HasSubstr("--only nosuch names no check (the checks: hydrostatic dfsph_rest martin_moyce slosh archimedes"));
    const Result wrong = run("study accuracy --only thin_wall --no-plots --out " + dir.string());
    EXPECT_EQ(wrong.code, 2);
    EXPECT_THAT(wrong.output, HasSubstr("applies to sphdemo study validation only"));
    fs::remove_all(dir);
}
