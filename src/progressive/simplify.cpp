#include "pmtok/error.hpp"
#include "progressive/engines.hpp"

namespace pmtok {

const char* to_string(Engine engine) {
    switch (engine) {
        case Engine::fast: return "fast";
        case Engine::cgal: return "cgal";
        case Engine::reference: return "reference";
    }
    return "fast";
}

Engine engine_from_string(const std::string& name) {
    if (name == "fast") return Engine::fast;
    if (name == "cgal") return Engine::cgal;
    if (name == "reference") return Engine::reference;
    throw Error(ErrorKind::invalid_argument, "unknown engine '" + name + "' (expected fast, cgal or reference)");
}

ProgressiveMesh simplify(const QuantizedMesh& mesh, Engine engine, SimplifyReport* report) {
    // Both engines start from build_corner_mesh (the cgal engine through build_surface_mesh), which
    // checks the preconditions.
    SimplifyReport local;
    SimplifyReport& r = report ? *report : local;
    r = SimplifyReport{};
    switch (engine) {
        case Engine::fast: return simplify_fast(mesh, r);
        case Engine::cgal: return simplify_cgal(mesh, r);
        case Engine::reference: return simplify_reference(mesh, r);
    }
    return simplify_fast(mesh, r);
}

}  // namespace pmtok
