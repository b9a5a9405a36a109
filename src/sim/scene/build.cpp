// A scene from its parsed file: the overrides applied, then each table read and checked in turn, then
// the limits that follow from several keys. Every message names the file and line (or the --set
// option), the key and what is allowed.
#include <algorithm>
#include <cstdio>
#include <fstream>

#include "sim/effects/effect.hpp"
#include "sim/neighbors/neighborhood.hpp"
#include "sim/neighbors/spatial_hash.hpp"
#include "sim/scene/reading.hpp"

namespace sph::scenefile {

namespace {

KernelKind kernelFromName(const std::string& s) {
    if (s == "muller") return KernelKind::Muller;
    if (s == "gaussian") return KernelKind::Gaussian;
    return KernelKind::CubicSpline;
}

/// notes: the panel's "try this" lines.
void readNotes(const Reader& r, const toml::table& root, Scene& s) {
    const toml::node* n = root.get("notes");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) r.fail(n, "notes", "must be an array of strings, e.g. notes = [\"raise B and watch the compression fall\"]");
    if (a->size() > kMaxNotes) r.fail(n, "notes", "has " + std::to_string(a->size()) + " lines; allowed: at most " + std::to_string(kMaxNotes));
    for (const toml::node& e : *a) {
        const auto line = e.value<std::string>();
        if (!line) r.fail(&e, "notes", "every entry must be a string");
        if (line->empty() || line->size() > kMaxNoteLength)
            r.fail(&e, "notes", "a line has " + std::to_string(line->size()) + " characters; allowed: 1 to " + std::to_string(kMaxNoteLength));
        if (std::any_of(line->begin(), line->end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
            r.fail(&e, "notes", "a line holds a control character (a newline?); write one line per entry");
        s.notes.push_back(*line);
    }
}

/// effects = [...]: names from the registry, each once.
void readEffects(const Reader& r, const toml::table& root, Scene& s) {
    const toml::node* n = root.get("effects");
    if (!n)
        throw SceneError(r.label() + ": effects: is required, e.g. effects = [\"gravity\", \"pressure\", \"viscosity\"]; known: " +
                         knownEffectNames());
    const toml::array* a = n->as_array();
    if (!a) r.fail(n, "effects", "must be an array of names, e.g. [\"gravity\", \"pressure\", \"viscosity\"]; known: " + knownEffectNames());
    for (const toml::node& e : *a) {
        const auto name = e.value<std::string>();
        if (!name) r.fail(n, "effects", "every entry must be a string; known: " + knownEffectNames());
        const auto eff = effectFromName(*name);
        if (!eff) r.fail(n, "effects", "unknown effect '" + *name + "'; known: " + knownEffectNames());
        if (contains(s.effects, *eff)) r.fail(n, "effects", "'" + *name + "' is listed twice");
        s.effects.push_back(*eff);
    }
}

void readDomain(const Reader& r, const toml::table& root, Scene& s) {
    const toml::table* domain = r.table(root, "domain");
    if (!domain) throw SceneError(r.label() + ": domain: is required ([domain] with min and max, metres)");
    r.checkKeys(*domain, "domain", "domain");
    s.domain.min = r.vec3(*domain, "domain", "min", {}, 1e3f, true);
    s.domain.max = r.vec3(*domain, "domain", "max", {}, 1e3f, true);
    for (int a = 0; a < 3; ++a)
        if (!(s.domain.max[a] > s.domain.min[a]))
            r.fail(domain->get("max"), "domain.max",
                   "must exceed domain.min on every axis (min " + fmt(s.domain.min) + ", max " + fmt(s.domain.max) + ")");
}

void readParticles(const Reader& r, const toml::table& root, Scene& s) {
    const toml::table* t = r.table(root, "particles");
    if (!t) return;
    SolverParams& p = s.params;
    r.checkKeys(*t, "particles", "particles");
    p.spacing = static_cast<float>(r.number(*t, "particles", "spacing", p.spacing, 1e-4, 1.0, "m"));
    s.maxParticles = static_cast<std::size_t>(r.integer(*t, "particles", "max_count", static_cast<std::int64_t>(s.maxParticles), 1, kParticleLimit));
    const std::string outside = r.choice(*t, "particles", "outside", "error", {"error", "drop", "clamp"});
    s.outside = outside == "error" ? OutsidePolicy::Error : (outside == "drop" ? OutsidePolicy::Drop : OutsidePolicy::Clamp);
}

/// [solver] (its mu is read with the viscosity effect's parameters, readEffectParams).
void readSolver(const Reader& r, const toml::table& root, SolverParams& p) {
    const toml::table* t = r.table(root, "solver");
    if (!t) return;
    r.checkKeys(*t, "solver", "solver");
    p.h = static_cast<float>(r.number(*t, "solver", "h", p.h, 1e-4, 1.0, "m"));
    p.B = static_cast<float>(r.number(*t, "solver", "B", p.B, 1e-3, 1e9, "Pa"));
    p.gamma = static_cast<float>(r.number(*t, "solver", "gamma", p.gamma, 1.0, 10.0, ""));
    p.rho0 = static_cast<float>(r.number(*t, "solver", "rho0", p.rho0, 1.0, 1e5, "kg/m^3"));
    p.dt = static_cast<float>(r.number(*t, "solver", "dt", p.dt, 1e-7, 0.05, "s"));
    p.kernel = kernelFromName(r.choice(*t, "solver", "kernel", "cubic_spline", {"cubic_spline", "muller", "gaussian"}));
    p.eos = r.choice(*t, "solver", "eos", "tait", {"tait", "ideal_gas"}) == "tait" ? Eos::Tait : Eos::IdealGas;
    const std::string f = r.choice(*t, "solver", "neighbor_form", "auto", {"auto", "lists", "ranges"});
    p.neighborForm = f == "lists" ? NeighborChoice::Lists : f == "ranges" ? NeighborChoice::Ranges : NeighborChoice::Auto;
    p.clampNegativePressure = r.boolean(*t, "solver", "clamp_negative_pressure", p.clampNegativePressure);
    p.gravity = r.vec3(*t, "solver", "gravity", p.gravity, 1e3f);
    p.adaptiveDt = r.boolean(*t, "solver", "adaptive_dt", p.adaptiveDt);
    p.cfl = static_cast<float>(r.number(*t, "solver", "cfl", p.cfl, 0.01, 1.0, ""));
    p.maxRetries = static_cast<int>(r.integer(*t, "solver", "max_retries", p.maxRetries, 0, 30));
    const std::string m = r.choice(*t, "solver", "method", "wcsph", {"wcsph", "dfsph", "pbf"});
    p.method = m == "dfsph" ? PressureMethod::Dfsph : m == "pbf" ? PressureMethod::Pbf : PressureMethod::Wcsph;
}

void readDfsph(const Reader& r, const toml::table& root, DfsphParams& d) {
    const toml::table* t = r.table(root, "dfsph");
    if (!t) return;
    r.checkKeys(*t, "dfsph", "dfsph");
    d.tolerancePct = static_cast<float>(r.number(*t, "dfsph", "tolerance_pct", d.tolerancePct, 1e-4, 10.0, "%"));
    d.divergenceTolerancePct = static_cast<float>(r.number(*t, "dfsph", "divergence_tolerance_pct", d.divergenceTolerancePct, 1e-4, 10.0, "%"));
    d.maxIterations = static_cast<int>(r.integer(*t, "dfsph", "max_iterations", d.maxIterations, 2, 1000));
    d.warmStart = r.boolean(*t, "dfsph", "warm_start", d.warmStart);
    d.cfl = static_cast<float>(r.number(*t, "dfsph", "cfl", d.cfl, 0.01, 1.0, ""));
    d.maxDt = static_cast<float>(r.number(*t, "dfsph", "max_dt", d.maxDt, 1e-6, 0.05, "s"));
}

void readPbf(const Reader& r, const toml::table& root, PbfParams& b) {
    const toml::table* t = r.table(root, "pbf");
    if (!t) return;
    r.checkKeys(*t, "pbf", "pbf");
    b.iterations = static_cast<int>(r.integer(*t, "pbf", "iterations", b.iterations, 1, 1000));
    b.tolerancePct = static_cast<float>(r.number(*t, "pbf", "tolerance_pct", b.tolerancePct, 0.0, 10.0, "% (0: a fixed iteration count)"));
    b.warmStart = r.boolean(*t, "pbf", "warm_start", b.warmStart);
    b.epsilon = static_cast<float>(r.number(*t, "pbf", "epsilon", b.epsilon, 1e-6, 10.0, "(of the rest gradient norm)"));
    b.scorrK = static_cast<float>(r.number(*t, "pbf", "scorr_k", b.scorrK, 0.0, 1.0, ""));
    b.scorrN = static_cast<float>(r.integer(*t, "pbf", "scorr_n", static_cast<std::int64_t>(b.scorrN), 1, 15));
    b.scorrDq = static_cast<float>(r.number(*t, "pbf", "scorr_dq", b.scorrDq, 0.01, 0.9, "(of the kernel support)"));
    b.xsph = static_cast<float>(r.number(*t, "pbf", "xsph", b.xsph, 0.0, 1.0, ""));
    b.cfl = static_cast<float>(r.number(*t, "pbf", "cfl", b.cfl, 0.01, 4.0, ""));
    b.maxDt = static_cast<float>(r.number(*t, "pbf", "max_dt", b.maxDt, 1e-6, 0.05, "s"));
}

/// h's kernel support in 1.2 .. 12 spacings.
void checkSupport(const Reader& r, const toml::table& root, const SolverParams& p) {
    const toml::table* t = root.get_as<toml::table>("solver");
    const toml::node* at = t && t->get("h") ? t->get("h") : static_cast<const toml::node*>(t);
    const float ratio = kernelSupport(p.kernel, p.h) / p.spacing;
    if (!(ratio >= kMinSupportSpacings && ratio <= kMaxSupportSpacings))
        r.fail(at, "solver.h",
               "kernel support " + fmt(kernelSupport(p.kernel, p.h)) + " m (" + std::string(kernelName(p.kernel)) + ", h = " + fmt(p.h) + ") is " +
                   fmt(ratio) + " particle spacings; allowed: 1.2 .. 12 spacings (spacing = " + fmt(p.spacing) + " m)");
}

void readBoundary(const Reader& r, const toml::table& root, SolverParams& p) {
    const toml::table* t = r.table(root, "boundary");
    if (!t) return;
    r.checkKeys(*t, "boundary", "boundary");
    p.boundary = r.choice(*t, "boundary", "method", "clamp", {"clamp", "particles"}) == "clamp" ? BoundaryMethod::Clamp : BoundaryMethod::Particles;
    p.restitution = static_cast<float>(r.number(*t, "boundary", "restitution", p.restitution, 0.0, 1.0, ""));
    p.boundaryLayers = static_cast<int>(r.integer(*t, "boundary", "layers", p.boundaryLayers, 0, 8));
}

void readCamera(const Reader& r, const toml::table& root, Camera& c) {
    const toml::table* t = r.table(root, "camera");
    if (!t) return;
    r.checkKeys(*t, "camera", "camera");
    c.eye = r.vec3(*t, "camera", "eye", c.eye, 1e4f);
    c.target = r.vec3(*t, "camera", "target", c.target, 1e4f);
    c.up = r.vec3(*t, "camera", "up", c.up, 1e4f);
    c.fovDeg = static_cast<float>(r.number(*t, "camera", "fov_deg", c.fovDeg, 10.0, 120.0, "degrees"));
}

/// One [[fluid]] block: inside the domain (unless particles.outside lets it out), overlapping none before it.
FluidBlock readBlock(const Reader& r, const toml::table& bt, const std::string& prefix, const Scene& s) {
    r.checkKeys(bt, "fluid", prefix);
    FluidBlock b;
    b.min = r.vec3(bt, prefix, "min", {}, 1e3f, true);
    b.max = r.vec3(bt, prefix, "max", {}, 1e3f, true);
    b.velocity = r.vec3(bt, prefix, "velocity", {}, 1e3f);
    b.latticeScale = static_cast<float>(r.number(bt, prefix, "lattice_scale", 1.0, 0.01, 10.0, ""));
    const glm::vec3 tol = 1e-5f * (s.domain.max - s.domain.min);
    for (int a = 0; a < 3; ++a) {
        if (!(b.max[a] > b.min[a]))
            r.fail(bt.get("max"), prefix + ".max", "must exceed " + prefix + ".min on every axis (min " + fmt(b.min) + ", max " + fmt(b.max) + ")");
        if (s.outside == OutsidePolicy::Error && (b.min[a] < s.domain.min[a] - tol[a] || b.max[a] > s.domain.max[a] + tol[a]))
            r.fail(&bt, prefix,
                   "block " + fmt(b.min) + " .. " + fmt(b.max) + " lies outside the domain; allowed: inside " + fmt(s.domain.min) + " .. " +
                       fmt(s.domain.max) + " (or particles.outside = \"drop\" or \"clamp\")");
    }
    for (std::size_t k = 0; k < s.blocks.size(); ++k) {
        const FluidBlock& o = s.blocks[k];
        bool overlap = true;
        for (int a = 0; a < 3; ++a) overlap = overlap && b.min[a] < o.max[a] - tol[a] && o.min[a] < b.max[a] - tol[a];
        if (overlap) r.fail(&bt, prefix, "overlaps fluid." + std::to_string(k) + " (blocks would put particles on top of each other)");
    }
    return b;
}

void readBlocks(const Reader& r, const toml::table& root, Scene& s) {
    const toml::node* n = root.get("fluid");
    if (!n) return;
    const toml::array* blocks = n->as_array();
    if (!blocks || !blocks->is_array_of_tables()) r.fail(n, "fluid", "must be a list of [[fluid]] tables");
    for (std::size_t i = 0; i < blocks->size(); ++i)
        s.blocks.push_back(readBlock(r, *(*blocks)[i].as_table(), "fluid." + std::to_string(i), s));
}

/// The limits that follow from several keys: the particle budget and the neighbour grid's size.
void checkLimits(const std::string& label, const Scene& s) {
    const SolverParams& p = s.params;
    const std::size_t count = s.particleCount();
    if (count > s.maxParticles)
        throw SceneError(label + ": particles.max_count: the fluid blocks make " + std::to_string(count) + " particles at spacing " +
                         fmt(p.spacing) + " m, more than the limit of " + std::to_string(s.maxParticles) +
                         "; allowed: raise particles.max_count (at most " + std::to_string(kParticleLimit) + ") or the spacing");
    const std::size_t cells = gridCellCount(s.domain.min, s.domain.max, kernelSupport(p.kernel, p.h));
    if (cells > kMaxGridCells)
        throw SceneError(label + ": solver.h: the neighbour grid would need " + std::to_string(cells) + " cells (domain " + fmt(s.domain.min) +
                         " .. " + fmt(s.domain.max) + ", cell " + fmt(kernelSupport(p.kernel, p.h)) + " m); allowed: at most " +
                         std::to_string(kMaxGridCells) + ": use a larger h or a smaller domain");
}

}  // namespace

Scene buildScene(toml::table& root, const std::string& label, const std::string& defaultName, const std::vector<std::string>& overrides) {
    for (const auto& o : overrides) applyOverride(root, o);
    Reader r(label);
    r.checkKeys(root, "", "");
    Scene s;
    s.name = r.string(root, "", "name", defaultName);
    s.description = r.string(root, "", "description", "");
    readNotes(r, root, s);
    readEffects(r, root, s);
    readDomain(r, root, s);
    readParticles(r, root, s);
    readSolver(r, root, s.params);
    readDfsph(r, root, s.params.dfsph);
    readPbf(r, root, s.params.pbf);
    readEffectParams(r, root, s);
    checkSupport(r, root, s.params);
    readBoundary(r, root, s.params);
    readCamera(r, root, s.camera);
    readBlocks(r, root, s);
    readElements(r, root, s);
    checkLimits(label, s);
    return s;
}

}  // namespace sph::scenefile

namespace sph {

Scene parseScene(std::string_view text, const std::string& label, const std::vector<std::string>& overrides) {
    toml::table root;
    try {
        root = toml::parse(text, label);
    } catch (const toml::parse_error& e) {
        throw SceneError(label + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                         ": TOML syntax error: " + std::string(e.description()));
    }
    std::string stem = std::filesystem::path(label).stem().string();
    Scene s = scenefile::buildScene(root, label, stem, overrides);
    s.file = label;
    return s;
}

Scene loadScene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    const std::string label = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw SceneError(label + ": scene file not found");
    std::FILE* f = std::fopen(label.c_str(), "rb");
    if (!f) throw SceneError(label + ": cannot read the scene file");
    std::string text;
    char buf[4096];
    for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
    std::fclose(f);
    return parseScene(text, label, overrides);
}

SceneError::SceneError(const std::string& message) : std::runtime_error(oneLine(message)) {}

std::string oneLine(std::string_view text) {
    std::string out;
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        } else out += ch;
    }
    return out;
}

std::string aliasHelp() {
    std::string s;
    for (const auto& [a, f] : scenefile::aliases()) s += (s.empty() ? "" : ", ") + a + " = " + f;
    return s;
}

}  // namespace sph
