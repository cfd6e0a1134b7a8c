#include <string>

#include "engine/collision/collision.hpp"

namespace qs {

std::string describe(const Model& model, const Contact& contact) {
    const auto& names = model.bodies.name;
    std::string s = "body " + names[contact.body] + " hits ";
    if (contact.self) return s + "body " + names[contact.other] + " (self-collision)";
    const Obstacles& o = model.obstacles;
    std::size_t k = contact.other;
    if (k < o.box_name.size()) return s + "box " + o.box_name[k];
    k -= o.box_name.size();
    // The file's own word: a round obstacle of a plane world is a `disk`.
    if (k < o.sphere_name.size()) return s + (model.world == WorldKind::Plane ? "disk " : "sphere ") + o.sphere_name[k];
    k -= o.sphere_name.size();
    if (k < o.capsule_name.size()) return s + "capsule " + o.capsule_name[k];
    return s + "obstacle #" + std::to_string(contact.other);
}

}  // namespace qs
