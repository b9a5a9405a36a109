#pragma once
// `sphdemo study validation`: every physical claim of the scenes and the docs, checked by running it.
// Each check runs the same code as its test (sim/validation/) and gives a row: the claim, the reference
// value and where it comes from, the measured value, the tolerance, pass or fail, and the command that
// reproduces it. The rows become docs/validation.md (the quick form; the suite checks that the
// committed page matches a fresh run) with a plot where a curve says more than a number.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/cli/options.hpp"

namespace sph::app {

struct ValidationRow {
    std::string id;         ///< the check's name (`--only` takes it)
    std::string claim;      ///< what the scene or the docs state
    std::string reference;  ///< the reference value
    std::string source;     ///< where it comes from
    std::string measured;   ///< what the run gave
    std::string tolerance;  ///< the band the claim allows
    bool pass = false;
    std::string test;       ///< the test that asserts the same (ctest -R)
};

/// A curve for a plot: columns of numbers with a header naming them.
struct ValidationCurve {
    std::string name;    ///< the file's stem: validation/<name>.dat and .png
    std::string header;  ///< "# T Z_measured Z_simulated"
    std::vector<std::vector<double>> rows;
};

struct ValidationResult {
    std::vector<ValidationRow> rows;
    std::vector<ValidationCurve> curves;
};

/// Runs the checks whose id starts with `only` (all for ""), calling `progress` after each row.
/// `assets` holds scenes/ and reference/. `full`: more cases (every solver, both spacings).
[[nodiscard]] ValidationResult runValidation(bool full, const std::string& only, const std::filesystem::path& assets,
                                             const std::function<void(const ValidationRow&)>& progress = {});

/// The check ids, in the page's order.
[[nodiscard]] std::vector<std::string> validationIds();

/// docs/validation.md's text for the rows (no timings: a fresh run of the same form gives the same bytes).
[[nodiscard]] std::string validationPage(const ValidationResult& r, bool full);
/// The gnuplot script that draws validation/<curve>.png from validation/<curve>.dat.
[[nodiscard]] std::string validationGnuplot(const ValidationResult& r);

/// `sphdemo study validation [--quick|--full] [--only ID] [--out DIR] [--no-plots]`: writes
/// DIR/validation.md and DIR/validation/ (data, script, plots). Exit 0, or 1 when a claim failed, a
/// run blew up, gnuplot is missing or the folder cannot be written.
int runValidationStudy(const StudyOptions& o);

}  // namespace sph::app
