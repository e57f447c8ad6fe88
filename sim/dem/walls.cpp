#include "sim/dem/walls.hpp"

namespace je::dem {

void validate(const Walls& w) {
  if (w.right && !(w.lx > 0)) throw InputError("", "walls.right", "right wall needs domain width lx > 0");
  if (w.top && !(w.ly > 0)) throw InputError("", "walls.top", "top wall needs domain height ly > 0");
  for (const auto& s : w.segments)
    if ((s.b - s.a).norm() <= 0) throw InputError("", "walls.segments", "wall segment has zero length");
}

}  // namespace je::dem
