#include "towsim/model/model.hpp"

#include <numeric>

namespace towsim {

double Cable::scope() const { return std::accumulate(link_length.begin(), link_length.end(), 0.0); }

// Slots of a body block from `o` on (state_layout.hpp); returns the offset after it.
namespace {

int body_slots(const CableEnd& end, int o, BodySlots& B) {
  if (!end.is_body()) return o;
  B.begin = o;
  B.pose = o;
  o += BodySlots::kPoseSize;
  B.surfaces = end.type == CableEnd::Type::vehicle ? end.vehicle.surface_count()
                                                   : static_cast<int>(end.towfish.surfaces.size());
  B.actuators = o;
  o += 2 * B.surfaces;
  B.control = o;
  B.controls = end.type == CableEnd::Type::vehicle ? StateLayout::kVehicleControls : StateLayout::kTowfishControls;
  o += B.controls;
  if (end.type == CableEnd::Type::vehicle) {
    B.engine = o;
    o += StateLayout::kEngineSize;
    B.tanks = o;
    B.tank_count = static_cast<int>(end.vehicle.tanks.size());
    o += B.tank_count;
    B.fuel = o++;
    B.guidance = o;
    o += StateLayout::kGuidanceSize;
  }
  B.end = o;
  return o;
}

}  // namespace

StateLayout make_layout(const Model& m) {
  StateLayout L;
  L.links = m.cable.links();
  int o = body_slots(m.top, 0, L.top);
  L.joint_offset = o;
  L.free_joints = L.links == 0 ? 0 : L.links - 1 + (m.bottom.is_point() ? 1 : 0);
  o += 6 * L.free_joints;
  if (!m.docked) o = body_slots(m.bottom, o, L.bottom);
  L.size = o;
  return L;
}


}  // namespace towsim
