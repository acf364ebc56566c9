#pragma once
// The layers' namespaces and what each one sees. Every folder of src/ is a layer with its own
// namespace needlesteer::<layer>; the core layer is the root namespace needlesteer itself, since
// its vocabulary (Vec3, Pose, the errors, ConfigVisitor) is every layer's. Each namespace below
// names the layers it links against (src/<layer>/CMakeLists.txt), so a name resolves downward
// only, and two layers that define the same name define two types (no ODR clash), which an
// upper layer that sees both must qualify. Using-directives are transitive: sim sees fem, and
// through it mesh. io (files, hashes, JSON, the YAML reader and writer) sits just above core and
// is seen by the layers that read or write files: nn, store and every layer above them.
namespace needlesteer {
namespace io {}
namespace mesh {}
namespace fem {
using namespace mesh;
}
namespace sim {
using namespace fem;
}
namespace robot {}
namespace scene {
using namespace sim;
}
namespace nn {
using namespace io;
}
namespace control {
using namespace scene;
using namespace robot;
using namespace nn;
}  // namespace control
namespace store {
using namespace io;
}
namespace study {
using namespace control;
using namespace store;
}  // namespace study
namespace learn {
using namespace study;
}
namespace report {
using namespace store;
using namespace mesh;
using namespace nn;
}  // namespace report
namespace cli {
using namespace learn;
using namespace report;
}  // namespace cli
}  // namespace needlesteer
