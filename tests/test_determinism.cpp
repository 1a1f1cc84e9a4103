// Golden token hashes of meshes full of equal costs and of the bunny, with both engines, two grid
// sizes and augmentation: a build of pmtok that collapses in any other order (another compiler, flag
// set or CPU; docs/format.md, "Determinism") fails here. scripts/check_determinism.sh compares whole
// builds on more meshes; this catches the build the tests run on.
#include <gtest/gtest.h>

#include <cstdio>

#include "generators.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"

using namespace pmtok;

namespace {

uint64_t fnv1a(const std::vector<Token>& tokens) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (const Token t : tokens)
        for (int byte = 0; byte < 2; ++byte) h = (h ^ ((t >> (8 * byte)) & 0xff)) * 0x100000001b3ULL;
    return h;
}

struct Golden {
    const char* mesh;
    Engine engine;
    uint32_t bins;
    uint32_t variant;  // random_augmentation(7, 0, variant); 0 is the mesh itself
    uint64_t hash;
};

Mesh named(const std::string& name) {
    if (name == "flat_grid_12") return gen::flat_grid(12);
    if (name == "grid_10") return gen::grid(10);
    if (name == "icosphere_3") return gen::icosphere(3);
    if (name == "octahedron") return gen::octahedron();
    if (name == "torus_12x8") return gen::torus(12, 8);
    return read_mesh(std::string(PMTOK_DATA_DIR) + "/" + name);
}

const Golden kGolden[] = {
    {"flat_grid_12", Engine::fast, 128, 0, 0x56c4a427e8a4fd8c},
    {"flat_grid_12", Engine::fast, 1024, 0, 0x851f69afb6416fb5},
    {"flat_grid_12", Engine::cgal, 128, 0, 0x0acbdc4c442331b0},
    {"flat_grid_12", Engine::fast, 128, 1, 0xd50a2beedce9a195},
    {"flat_grid_12", Engine::fast, 128, 2, 0x8a4afb8e61c34816},
    {"grid_10", Engine::fast, 128, 0, 0x2a7c84d85c207bfe},
    {"grid_10", Engine::cgal, 1024, 0, 0xd10a70e73518cad9},
    {"icosphere_3", Engine::fast, 128, 0, 0xfc212fc1db947212},
    {"icosphere_3", Engine::fast, 1024, 0, 0x330265bd85be3bac},
    {"icosphere_3", Engine::cgal, 128, 0, 0xf4bf9ab65e370631},
    {"icosphere_3", Engine::fast, 1024, 3, 0x44302405eac38aff},
    {"octahedron", Engine::fast, 128, 0, 0x5612dd0dd3d75984},
    {"torus_12x8", Engine::fast, 128, 0, 0x8d1c566d68118da2},
    {"torus_12x8", Engine::cgal, 128, 0, 0x8122280356e38762},
    {"torus_12x8", Engine::fast, 4096, 1, 0xe477e4e5541ba7ff},
    {"bunny.obj", Engine::fast, 128, 0, 0xbece49e634bf0fe8},
    {"bunny.obj", Engine::fast, 1024, 0, 0xebb7ff6e9ed26235},
    {"bunny.obj", Engine::cgal, 128, 0, 0x594079a86fbf6bb6},
    {"bunny.obj", Engine::fast, 128, 1, 0x4b9dee28786f9a37},
    {"bunny.obj", Engine::cgal, 1024, 2, 0x077f6ec4947a3d57},
};

}  // namespace

TEST(Determinism, TokenHashesAreTheReferenceBuilds) {
    for (const Golden& g : kGolden) {
        EncodeOptions o;
        o.engine = g.engine;
        o.bins = g.bins;
        o.augmentation = random_augmentation(7, 0, g.variant);
        const EncodeResult r = encode_mesh(named(g.mesh), o);
        ASSERT_TRUE(r.accepted()) << g.mesh;
        char got[32];
        std::snprintf(got, sizeof got, "0x%016llx", static_cast<unsigned long long>(fnv1a(r.tokens)));
        EXPECT_EQ(fnv1a(r.tokens), g.hash) << g.mesh << " engine " << to_string(g.engine) << " bins " << g.bins
                                           << " variant " << g.variant << ": " << got;
    }
}
