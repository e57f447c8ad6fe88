#include "sim/lbm/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/core/core.hpp"
#include "sim/lbm/collision.hpp"

namespace je::lbm {

namespace {

enum class LinkKind { None, Wall, Inlet, Outlet };

// Side index as in InletSpec: 0 left, 1 right, 2 bottom, 3 top.
SideKind kind_of(const SideSpec& s, int side) {
  switch (side) {
    case 0: return s.left;
    case 1: return s.right;
    case 2: return s.bottom;
    default: return s.top;
  }
}

constexpr int kNormalX[4] = {-1, 1, 0, 0};  // outward normals
constexpr int kNormalY[4] = {0, 0, -1, 1};

}  // namespace

template <class T>
void DomainBoundary<T>::build(int nx, int ny, const SideSpec& sides,
                              const std::vector<InletSpec>& inlets, const std::uint8_t* flags) {
  ensure(nx > 0 && ny > 0, "DomainBoundary::build: empty domain");
  nx_ = nx;
  ny_ = ny;
  if ((sides.left == SideKind::Periodic) != (sides.right == SideKind::Periodic))
    throw DomainError("lbm", "sides.x", "left and right must both be periodic or neither");
  if ((sides.bottom == SideKind::Periodic) != (sides.top == SideKind::Periodic))
    throw DomainError("lbm", "sides.y", "bottom and top must both be periodic or neither");
  periodic_x_ = sides.left == SideKind::Periodic;
  periodic_y_ = sides.bottom == SideKind::Periodic;
  for (std::size_t k = 0; k < inlets.size(); ++k) {
    const InletSpec& in = inlets[k];
    const std::string param = "inlet[" + std::to_string(k) + "]";
    if (in.side < 0 || in.side > 3) throw DomainError("lbm", param + ".side", "side must be 0..3");
    if (kind_of(sides, in.side) == SideKind::Periodic)
      throw DomainError("lbm", param + ".side", "an inlet cannot sit on a periodic side");
    const double len = in.side < 2 ? ny : nx;
    if (!(in.start >= 0 && in.end <= len && in.start < in.end))
      throw DomainError("lbm", param + ".segment", "segment must satisfy 0 <= start < end <= side length");
  }
  n_inlets_ = inlets.size();
  kappa_ = sides.outlet_pressure_relaxation;
  if (!(kappa_ >= 0.0 && kappa_ <= 1.0))
    throw DomainError("lbm", "outlet_pressure_relaxation", "must lie in [0, 1]");
  beta_in_ = sides.outlet_backflow_anchor;
  beta_out_ = sides.outlet_outflow_anchor;
  if (!(beta_in_ >= 0.0 && beta_out_ >= 0.0) || !std::isfinite(beta_in_) || !std::isfinite(beta_out_))
    throw DomainError("lbm", "outlet_anchors", "outlet anchors must be finite and >= 0");
  walls_.clear();
  inlets_.clear();
  outlets_.clear();
  outlet_prev_.clear();
  outlet_started_ = false;
  const int s = nx + 2;
  auto id = [s](int x, int y) { return std::uint32_t((y + 1) * s + (x + 1)); };

  // Where link (x, y, q) crosses side `side`, as a coordinate along that side: the cell centre
  // for the link normal to the side, the cell face (centre +- 1/2) for a diagonal link.
  auto crossing = [](int side, int x, int y, int q) {
    return side < 2 ? y + 0.5 + 0.5 * kCy[q] : x + 0.5 + 0.5 * kCx[q];
  };
  // Kind of side `side` for the link crossing it at `along`: an inlet segment overrides the
  // side where the link crosses it inside [start, end].
  auto side_link = [&](int side, double along, int& inlet) {
    for (std::size_t k = 0; k < inlets.size(); ++k)
      if (inlets[k].side == side && along >= inlets[k].start && along <= inlets[k].end) {
        inlet = int(k);
        return LinkKind::Inlet;
      }
    switch (kind_of(sides, side)) {
      case SideKind::Wall: return LinkKind::Wall;
      case SideKind::Outlet: return LinkKind::Outlet;
      default: return LinkKind::None;
    }
  };

  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (x > 0 && x < nx - 1 && y > 0 && y < ny - 1) continue;  // interior: no domain links
      if (flags && flags[id(x, y)] != kFluid) continue;
      for (int q = 1; q < kQ; ++q) {
        const int tx = x + kCx[q], ty = y + kCy[q];
        int crossed[2], nc = 0;
        if (tx < 0) crossed[nc++] = 0;
        if (tx >= nx) crossed[nc++] = 1;
        if (ty < 0) crossed[nc++] = 2;
        if (ty >= ny) crossed[nc++] = 3;
        if (nc == 0) continue;
        // Priority Wall > Inlet > Outlet > Periodic over the crossed sides.
        LinkKind kind = LinkKind::None;
        int inlet = -1, side_used = -1;
        for (int c = 0; c < nc; ++c) {
          int k_in = -1;
          const LinkKind k = side_link(crossed[c], crossing(crossed[c], x, y, q), k_in);
          if (int(k) > 0 && (kind == LinkKind::None || (k == LinkKind::Wall) ||
                             (k == LinkKind::Inlet && kind == LinkKind::Outlet))) {
            kind = k;
            side_used = crossed[c];
            if (k == LinkKind::Inlet) inlet = k_in;
          }
        }
        const std::uint32_t from = id(x, y), to = id(tx, ty);
        if (kind == LinkKind::Wall) {
          const double ut = sides.wall_tangential_velocity[side_used];
          const double uwx = side_used >= 2 ? ut : 0.0, uwy = side_used < 2 ? ut : 0.0;
          const double cu = kCx[q] * uwx + kCy[q] * uwy;
          walls_.push_back({from, to, std::uint8_t(q), T(-6.0 * kW[q] * cu)});
        } else if (kind == LinkKind::Inlet) {
          const InletSpec& in = inlets[inlet];
          // The wall velocity of a moving-wall bounce-back is the one where the link crosses
          // the wall (Ladd 1994, J. Fluid Mech. 271:285; Bouzidi, Firdaouss & Lallemand 2001,
          // Phys. Fluids 13:3452): the face for a diagonal link, not the cell centre. With the
          // centre value the two diagonals of a cell carried the same speed, the profile was a
          // staircase at the scale of one cell, and at the nozzle lips (where a cell half in the
          // nozzle sent its diagonals through the wall at full speed) this forced a grid-scale
          // pressure pattern: 17.8 % -> 9.1 % of 1/2 rho U^2 (MRT), 1.7 % -> 1.0 % (TRT 1/4)
          // in the free_jet_ci lattice. A crossing exactly on a segment end counts half (the
          // Poiseuille profile is 0 there anyway). Inflow per unit peak speed is then
          // 2/3 sum prof(centres) + 1/6 sum prof(faces): Simpson's rule of the profile integral,
          // exact for the parabola on a segment that starts and ends on cell faces.
          const double along = crossing(in.side, x, y, q);
          const double sn = (along - in.start) / (in.end - in.start);
          const bool on_end = along == in.start || along == in.end;
          const double prof = (in.profile == Profile::Poiseuille ? 4.0 * sn * (1.0 - sn) : 1.0) *
                              (on_end ? 0.5 : 1.0);
          // Unit inflow direction = -outward normal.
          const double cu = -(kCx[q] * kNormalX[in.side] + kCy[q] * kNormalY[in.side]) * prof;
          inlets_.push_back(
              {from, to, std::uint8_t(q), std::uint16_t(inlet), T(-6.0 * kW[q] * cu)});
        }
        if (kind == LinkKind::Outlet) {
          // Inner cell: the halo target moved back along the normal of the side used (for a
          // diagonal link it is a neighbour of x_f along the side). If it is solid (a disk cut
          // by the open side) or outside the domain (the corner link where two open sides
          // meet), there is no fluid to take the state from: the link closes as a half-way
          // bounce-back wall. Across a periodic side the inner cell is the wrapped halo cell
          // (filled by wrap_periodic first), fluid or not as its image.
          const int ix = tx - kNormalX[side_used], iy = ty - kNormalY[side_used];
          int wx = ix, wy = iy;
          if (periodic_x_) wx = (wx + nx) % nx;
          if (periodic_y_) wy = (wy + ny) % ny;
          const bool outside = wx < 0 || wx >= nx || wy < 0 || wy >= ny;
          if (outside || (flags && flags[id(wx, wy)] != kFluid)) {
            walls_.push_back({from, to, std::uint8_t(q), T(0)});
            continue;
          }
          outlets_.push_back({to, id(ix, iy), std::uint8_t(kOpp[q]),
                              std::int8_t(kNormalX[side_used]), std::int8_t(kNormalY[side_used])});
        }
      }
    }
  // Exact inflow: an inlet link injects coef * u_peak per step, so the discrete flux per unit
  // peak speed is the sum of its coefs. Where a segment end falls inside a cell the sampled
  // profile integrates with a small error (free_jet_ci nozzle: +0.05 %); scale each inlet's
  // coefs so the inflow is exactly rho0 u_peak times the profile's integral over [start, end]
  // (2/3 of the width for Poiseuille, the width for Uniform).
  for (std::size_t k = 0; k < inlets.size(); ++k) {
    double sum = 0;
    for (const InletLink& l : inlets_)
      if (l.inlet == k) sum += double(l.coef);
    const double width = inlets[k].end - inlets[k].start;
    const double target = (inlets[k].profile == Profile::Poiseuille ? 2.0 / 3.0 : 1.0) * width;
    if (sum > 0)
      for (InletLink& l : inlets_)
        if (l.inlet == k) l.coef = T(double(l.coef) * target / sum);
  }
  outlet_prev_.assign(outlets_.size(), T(0));
}

template <class T>
void DomainBoundary<T>::apply(Lattice<T>& lat, std::span<const double> u_peak) {
  ensure(lat.nx() == nx_ && lat.ny() == ny_, "DomainBoundary::apply: lattice size mismatch");
  ensure(u_peak.size() == n_inlets_, "DomainBoundary::apply: one peak velocity per inlet");
  if (periodic_x_ || periodic_y_) wrap_periodic(lat, periodic_x_, periodic_y_);
  T* src[kQ];
  for (int q = 0; q < kQ; ++q) src[q] = lat.src(q);
  for (const Link& l : walls_) src[kOpp[l.q]][l.to] = src[l.q][l.from] + l.coef;
  for (const InletLink& l : inlets_)
    src[kOpp[l.q]][l.to] = src[l.q][l.from] + l.coef * T(u_peak[l.inlet]);
  // Outlets (see the header): convective value, blended with f^eq(rho0, u_inner) by a weight
  // that grows with |u_n| (strongly for entering fluid). A convex combination of bounded
  // values, so nothing is extrapolated and nothing is amplified.
  const double cs = std::sqrt(kCs2);
  for (std::size_t k = 0; k < outlets_.size(); ++k) {
    const OutletLink& l = outlets_[k];
    const int qs = l.q_slot;
    const double f1 = src[qs][l.inner];
    double rho = 0, jx = 0, jy = 0;
    for (int q = 0; q < kQ; ++q) {
      const double f = src[q][l.inner];
      rho += f;
      jx += kCx[q] * f;
      jy += kCy[q] * f;
    }
    const double ux = jx / rho, uy = jy / rho;
    const double un = ux * l.nx + uy * l.ny, ma = un / cs;
    const double prev = outlet_started_ ? double(outlet_prev_[k]) : f1;
    const double lambda = std::max(0.0, un + cs);
    const double cbc = (prev + lambda * f1) / (1.0 + lambda);
    const double cu = kCx[qs] * ux + kCy[qs] * uy;
    const double feq0 = kW[qs] * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy));
    const double kap =
        std::min(1.0, kappa_ + (ma < 0.0 ? -beta_in_ * ma : beta_out_ * ma));
    const T v = T((1.0 - kap) * cbc + kap * feq0);
    src[qs][l.to] = v;
    outlet_prev_[k] = v;
  }
  outlet_started_ = true;
}

template <class T>
std::size_t DomainBoundary<T>::bytes_allocated() const {
  return walls_.capacity() * sizeof(Link) + inlets_.capacity() * sizeof(InletLink) +
         outlets_.capacity() * sizeof(OutletLink) + outlet_prev_.capacity() * sizeof(T);
}

template <class T>
void SolidLinks<T>::build(const Lattice<T>& lat) {
  links_.clear();
  const int nx = lat.nx(), ny = lat.ny();
  const std::uint8_t* fl = lat.flags();
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (fl[lat.idx(x, y)] != kFluid) continue;
      for (int q = 1; q < kQ; ++q) {
        const int tx = x + kCx[q], ty = y + kCy[q];
        if (tx < 0 || tx >= nx || ty < 0 || ty >= ny) continue;
        if (fl[lat.idx(tx, ty)] == kFluid) continue;
        links_.push_back({std::uint32_t(lat.idx(x, y)), std::uint32_t(lat.idx(tx, ty)),
                          std::uint8_t(q)});
      }
    }
}

template <class T>
void SolidLinks<T>::apply(Lattice<T>& lat) const {
  T* src[kQ];
  for (int q = 0; q < kQ; ++q) src[q] = lat.src(q);
  for (const Link& l : links_) src[kOpp[l.q]][l.to] = src[l.q][l.from];
}

template <class T>
void mark_solid(Lattice<T>& lat, const std::function<bool(double, double)>& inside) {
  for (int y = 0; y < lat.ny(); ++y)
    for (int x = 0; x < lat.nx(); ++x)
      if (inside(x + 0.5, y + 0.5)) lat.flags()[lat.idx(x, y)] = kSolid;
}

template class DomainBoundary<float>;
template class DomainBoundary<double>;
template class SolidLinks<float>;
template class SolidLinks<double>;
template void mark_solid<float>(Lattice<float>&, const std::function<bool(double, double)>&);
template void mark_solid<double>(Lattice<double>&, const std::function<bool(double, double)>&);

}  // namespace je::lbm
