#include "towsim/nav/patterns.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace towsim {

namespace {

constexpr double kPi = 3.14159265358979323846;
using V2 = Eigen::Vector2d;

V2 rotate(const V2& v, double a) { return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()}; }
V2 starboard(const V2& h) { return {-h.y(), h.x()}; }  // north-east axes: +90 deg of heading

class Path {
 public:
  Path(const V2& start, double spacing) : spacing_(spacing), at_(start) { w_.push_back({start.x(), start.y(), 0}); }

  /// Straight to p, waypoints every spacing (the last gap the remainder).
  void line(const V2& p, int turn) {
    const V2 d = p - at_;
    const double L = d.norm();
    const int n = static_cast<int>(std::floor(L / spacing_ + 1e-9));
    for (int k = 1; k <= n; ++k) add(at_ + d * (k * spacing_ / L), turn);
    if (L - n * spacing_ > 1e-9 * std::max(1.0, L)) add(p, turn);
    at_ = p;
  }
  /// Arc about centre c through `angle` (> 0 a starboard turn), in equal steps no longer than the spacing.
  void arc(const V2& c, double angle, int turn) {
    const double R = (at_ - c).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(angle) * R / spacing_ - 1e-9)));
    const V2 r0 = at_ - c;
    for (int k = 1; k <= n; ++k) add(c + rotate(r0, angle * k / n), turn);
    at_ = c + rotate(r0, angle);
  }
  const V2& at() const { return at_; }
  std::vector<Waypoint>& waypoints() { return w_; }

 private:
  void add(const V2& p, int turn) { w_.push_back({p.x(), p.y(), turn}); }
  double spacing_;
  V2 at_;
  std::vector<Waypoint> w_;
};

// Angle swept about c from a to b turning in direction dir (+1 starboard), in (0, 2 pi].
double sweep(const V2& c, const V2& a, const V2& b, double dir) {
  const V2 u = a - c, v = b - c;
  double ang = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));  // signed, + starboard
  ang *= dir;
  if (ang <= 1e-12) ang += 2.0 * kPi;
  return dir * ang;
}

}  // namespace

std::vector<Waypoint> figure8_waypoints(const Figure8& f) {
  const V2 h(std::cos(f.heading), std::sin(f.heading)), n = starboard(h);
  const double R = 0.5 * f.turn_diameter;
  Path p(f.start, f.spacing);
  p.line(f.start + f.leg_length * h, 0);
  const V2 cross = p.at();
  p.arc(cross + f.first_turn_sign * R * n, f.first_turn_sign * 2.0 * kPi, 1);
  p.arc(cross - f.first_turn_sign * R * n, -f.first_turn_sign * 2.0 * kPi, 2);
  p.line(cross + f.leg_length * h, 0);
  return p.waypoints();
}

SurveyPattern survey_pattern(const Survey& s) {
  SurveyPattern out;
  const V2 u(std::cos(s.heading), std::sin(s.heading)), n = s.side * starboard(u);
  const double R = 0.5 * s.min_turn_diameter, D = s.min_turn_diameter;
  auto lane_start = [&](int lane, double dir) {
    const V2 base = s.start + lane * s.lane_spacing * n;
    return dir > 0 ? base : V2(base + s.swath_length * u);
  };
  std::vector<bool> done(s.sweeps, false);
  Path p(s.start, s.spacing);
  int lane = 0, turn = 0;
  double dir = 1.0;
  for (int flown = 0; flown < s.sweeps; ++flown) {
    done[lane] = true;
    out.lane_order.push_back(lane);
    p.line(lane_start(lane, dir) + dir * s.swath_length * u, 0);
    if (flown + 1 == s.sweeps) break;
    int next = -1;
    for (int l = 0; l < s.sweeps && next < 0; ++l)
      if (!done[l] && std::abs(l - lane) * s.lane_spacing >= D - 1e-9) next = l;
    const bool keyhole = next < 0;
    if (keyhole)
      for (int l = 0; l < s.sweeps; ++l)
        if (!done[l] && (next < 0 || std::abs(l - lane) < std::abs(next - lane))) next = l;
    ++turn;
    // At the lane's end heading h; the next lane lies a distance d to side sigma (+1 starboard of h).
    const V2 h = dir * u, sb = starboard(h), E = p.at();
    const V2 target = lane_start(next, -dir);
    const double lateral = (target - E).dot(sb), sigma = lateral >= 0 ? 1.0 : -1.0, d = std::abs(lateral);
    if (!keyhole) {
      p.arc(E + sigma * R * sb, sigma * 0.5 * kPi, turn);
      p.line(p.at() + sigma * (d - D) * sb, turn);
      p.arc(E + sigma * (d - R) * sb, sigma * 0.5 * kPi, turn);
      out.turn_kind.push_back("u-turn");
    } else {
      // Away on C1, round C2 (tangent to both), back on C3 onto the lane.
      const V2 c1 = E - sigma * R * sb, c3 = E + sigma * (d + R) * sb;
      const double a = std::sqrt(std::max(0.0, 4.0 * R * R - (0.5 * d + R) * (0.5 * d + R)));
      const V2 c2 = E + a * h + sigma * 0.5 * d * sb;
      const V2 t1 = 0.5 * (c1 + c2), t2 = 0.5 * (c2 + c3);
      p.arc(c1, sweep(c1, E, t1, -sigma), turn);
      p.arc(c2, sweep(c2, p.at(), t2, sigma), turn);
      p.arc(c3, sweep(c3, p.at(), target, -sigma), turn);
      out.turn_kind.push_back("keyhole");
    }
    lane = next;
    dir = -dir;
  }
  out.waypoints = p.waypoints();
  return out;
}

void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& w, double speed) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error("cannot write " + path);
  os << "x_m,y_m,turn" << (speed > 0 ? ",t_s" : "") << "\n";
  os.precision(12);
  double t = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i > 0) t += std::hypot(w[i].x - w[i - 1].x, w[i].y - w[i - 1].y) / speed;
    os << w[i].x << "," << w[i].y << "," << w[i].turn;
    if (speed > 0) os << "," << t;
    os << "\n";
  }
  if (!os) throw std::runtime_error("cannot write " + path);
}

std::vector<Waypoint> read_waypoints_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the waypoint file");
  std::vector<Waypoint> w;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    auto number = [&](std::size_t i, double& v) {
      char* end = nullptr;
      v = std::strtod(cells[i].c_str(), &end);
      return end != cells[i].c_str() && *end == '\0' && std::isfinite(v);
    };
    double x = 0, y = 0, turn = 0;
    if (cells.size() < 2 || !number(0, x) || !number(1, y) || (cells.size() > 2 && !number(2, turn))) {
      if (no == 1 && w.empty()) continue;  // the header
      throw std::runtime_error(path + ":" + std::to_string(no) + ": expected x_m,y_m[,turn] numbers, got '" + line + "'");
    }
    w.push_back({x, y, static_cast<int>(turn)});
  }
  return w;
}

}  // namespace towsim
