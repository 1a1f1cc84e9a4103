#include "pmtok/error.hpp"
#include "progressive/engines.hpp"

namespace pmtok {

const char* to_string(Engine engine) { return engine == Engine::fast ? "fast" : "cgal"; }

Engine engine_from_string(const std::string& name) {
    if (name == "fast") return Engine::fast;
    if (name == "cgal") return Engine::cgal;
    throw Error(ErrorKind::invalid_argument, "unknown engine '" + name + "' (expected fast or cgal)");
}

ProgressiveMesh simplify(const QuantizedMesh& mesh, Engine engine, SimplifyReport* report) {
    // Both engines start from build_corner_mesh (the cgal engine through build_surface_mesh), which
    // checks the preconditions.
    SimplifyReport local;
    SimplifyReport& r = report ? *report : local;
    r = SimplifyReport{};
    return engine == Engine::fast ? simplify_fast(mesh, r) : simplify_cgal(mesh, r);
}

}  // namespace pmtok
