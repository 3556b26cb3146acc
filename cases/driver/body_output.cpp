#include "cases/driver/body_output.hpp"

namespace lbstall::bodyflow {

void write_surface(io::H5File& file, const std::string& group, const boundary::Surface& surface,
                   const boundary::SurfaceValues& v, const geometry::Pose& pose_in_block, double length,
                   double t) {
  const std::size_t n = surface.size();
  std::vector<double> s(n), xi(n), x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = surface.points[k].s;
    xi[k] = surface.points[k].xi;
    x[k] = (v.x[k] - pose_in_block.pivot[0]) / length;
    y[k] = (v.y[k] - pose_in_block.pivot[1]) / length;
  }
  file.create_group(group);
  file.write(group + "/s", s);
  file.write(group + "/xi", xi);
  file.write(group + "/x", x);
  file.write(group + "/y", y);
  file.write(group + "/cp", v.cp);
  file.write(group + "/cf", v.cf);
  file.write(group + "/omega_w", v.omega);
  file.write(group + "/dpds", v.dpds);
  file.write(group + "/rho_w", v.rho);
  file.write(group + "/domega_dn", v.domega_dn);
  file.set_attribute(group, "t", t);
  file.set_attribute(group, "alpha", pose_in_block.alpha * 180 / 3.14159265358979323846);
}

}  // namespace lbstall::bodyflow
