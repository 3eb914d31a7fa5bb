#include "towsim/nav/patterns.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "towsim/io/csv_file.hpp"
#include "towsim/io/decimal.hpp"

namespace towsim {

namespace {

constexpr double kPi = 3.14159265358979323846;
using V2 = Eigen::Vector2d;

V2 rotate(const V2& v, double a) { return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()}; }
V2 starboard(const V2& h) { return {-h.y(), h.x()}; }  // north-east axes: +90 deg of heading

class Path {
 public:
  Path(const V2& start, double spacing) : spacing_(spacing), at_(start) { w_.push_back({start.x(), start.y(), 0}); }

  /// Straight to p, waypoints every spacing (the last gap the remainder). A line shorter than a micrometre
  /// (a lane change a hair wider than the turn's diameter) adds none: its waypoint would coincide.
  void line(const V2& p, int turn) {
    const V2 d = p - at_;
    const double L = d.norm();
    if (L < 1e-6) {
      at_ = p;
      return;
    }
    const double count = std::floor(L / spacing_ + 1e-9);
    room_for(count + 1.0);
    const int n = static_cast<int>(count);
    for (int k = 1; k <= n; ++k) add(at_ + d * (k * spacing_ / L), turn);
    if (L - n * spacing_ > 1e-9 * std::max(1.0, L)) add(p, turn);
    at_ = p;
  }
  /// Arc about centre c through `angle` (> 0 a starboard turn), in equal steps no longer than the spacing.
  void arc(const V2& c, double angle, int turn) {
    const double R = (at_ - c).norm();
    const double count = std::max(1.0, std::ceil(std::abs(angle) * R / spacing_ - 1e-9));
    room_for(count);
    const int n = static_cast<int>(count);
    const V2 r0 = at_ - c;
    for (int k = 1; k <= n; ++k) add(c + rotate(r0, angle * k / n), turn);
    at_ = c + rotate(r0, angle);
  }
  const V2& at() const { return at_; }
  std::vector<Waypoint>& waypoints() { return w_; }

 private:
  void add(const V2& p, int turn) { w_.push_back({p.x(), p.y(), turn}); }
  // Before `more` waypoints are added (a double: a tiny spacing gives counts no int holds).
  void room_for(double more) const {
    if (!(static_cast<double>(w_.size()) + more <= static_cast<double>(kMaxWaypoints)))
      throw std::length_error("the pattern would have more than " + std::to_string(kMaxWaypoints) +
                              " waypoints: make waypoint_spacing_m larger or the pattern smaller");
  }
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

// The order in which to fly the lanes, starting on lane 0: fewest keyholes (lane changes narrower than the
// turn diameter), then least lateral transit. Exact over all orders by dynamic programming on (lanes flown,
// last lane) up to 12 lanes; beyond, greedy (the lowest-numbered lane left at least a diameter away, else
// the nearest).
std::vector<int> lane_order(int n, double spacing, double diameter) {
  auto narrow = [&](int a, int b) { return std::abs(a - b) * spacing < diameter - 1e-9; };
  std::vector<int> order = {0};
  if (n > 12) {
    std::vector<bool> done(n, false);
    done[0] = true;
    for (int k = 1; k < n; ++k) {
      int next = -1;
      for (int l = 0; l < n && next < 0; ++l)
        if (!done[l] && !narrow(l, order.back())) next = l;
      for (int l = 0; l < n && next < 0; ++l)
        if (!done[l] && (next < 0 || std::abs(l - order.back()) < std::abs(next - order.back()))) next = l;
      for (int l = 0; l < n; ++l)
        if (next < 0 && !done[l]) next = l;
      done[next] = true;
      order.push_back(next);
    }
    return order;
  }
  const std::size_t full = (std::size_t{1} << n) - 1;
  using Cost = std::pair<int, int>;  // keyholes, lanes of lateral transit
  const Cost inf{1 << 20, 1 << 20};
  std::vector<Cost> best((full + 1) * n, inf);
  std::vector<int> from((full + 1) * n, -1);
  best[1 * n + 0] = {0, 0};
  for (std::size_t mask = 1; mask <= full; ++mask)
    for (int last = 0; last < n; ++last) {
      const Cost c = best[mask * n + last];
      if (c == inf) continue;
      for (int l = 0; l < n; ++l) {
        if (mask & (std::size_t{1} << l)) continue;
        const std::size_t m2 = mask | (std::size_t{1} << l);
        const Cost c2{c.first + (narrow(last, l) ? 1 : 0), c.second + std::abs(l - last)};
        if (c2 < best[m2 * n + l]) {
          best[m2 * n + l] = c2;
          from[m2 * n + l] = last;
        }
      }
    }
  int last = 0;
  for (int l = 1; l < n; ++l)
    if (best[full * n + l] < best[full * n + last]) last = l;
  std::vector<int> rev;
  for (std::size_t mask = full; last >= 0;) {
    rev.push_back(last);
    const int prev = from[mask * n + last];
    mask &= ~(std::size_t{1} << last);
    last = prev;
  }
  return {rev.rbegin(), rev.rend()};
}

}  // namespace

std::vector<Waypoint> figure8_waypoints(const Figure8& f) {
  const V2 h(std::cos(f.heading), std::sin(f.heading)), n = starboard(h);
  const double R = 0.5 * f.turn_diameter;
  Path p(f.start, f.spacing);
  p.line(f.start + f.leg_length * h, 0);
  const V2 a = p.at();
  const double s = f.first_turn_sign, phi = f.loop_angle;
  p.arc(a + s * R * n, s * phi, 1);
  // The crossing leg is the circles' inner tangent through the leg's line at m, half of it to each turn: the
  // first loop ends (1 - cos phi) R to the side of the line, heading phi off it. A full loop leaves none.
  const V2 d = rotate(h, s * phi), b = p.at();
  const double half = phi < 2.0 * kPi - 1e-9 ? R * (1.0 - std::cos(phi)) / -std::sin(phi) : 0.0;
  const V2 m = b + half * d;
  if (half > 0.0) {
    p.line(m, 1);
    p.line(m + half * d, 2);
  }
  p.arc(p.at() - s * R * starboard(d), -s * phi, 2);
  p.line(p.at() + f.leg_length * h, 0);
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
  out.lane_order = lane_order(s.sweeps, s.lane_spacing, D);
  Path p(s.start, s.spacing);
  int turn = 0;
  double dir = 1.0;
  for (int flown = 0; flown < s.sweeps; ++flown) {
    const int lane = out.lane_order[flown];
    p.line(lane_start(lane, dir) + dir * s.swath_length * u, 0);
    if (flown + 1 == s.sweeps) break;
    const int next = out.lane_order[flown + 1];
    const bool keyhole = std::abs(next - lane) * s.lane_spacing < D - 1e-9;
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
  // Columns by position (x_m, y_m, turn), or named by a header line, which is the first line (past comments
  // and blank lines) when none of its cells is a number: then x_m and y_m are needed, turn is optional, and
  // t_s (the times that towsim preview writes) is read past.
  int col_x = 0, col_y = 1, col_turn = 2;
  std::size_t width = 0;  // cells per row when a header names them; 0: 2 or 3 cells
  std::vector<Waypoint> w;
  auto where = [&](int no) { return path + ":" + std::to_string(no) + ": "; };
  bool first = true;
  for (const io::CsvLine& l : io::read_csv_file(path, kMaxWaypointFileBytes, "waypoint file")) {
    const std::vector<std::string>& cells = l.cells;
    double v = 0.0;
    const bool first_line = std::exchange(first, false);
    if (first_line &&
        std::none_of(cells.begin(), cells.end(), [&](const std::string& c) { return io::parse_decimal(c, v); })) {
      col_x = col_y = col_turn = -1;
      int col_t = -1;  // read past
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string& name = cells[i];
        int* col = name == "x_m"    ? &col_x
                   : name == "y_m"  ? &col_y
                   : name == "turn" ? &col_turn
                   : name == "t_s"  ? &col_t
                                    : nullptr;
        if (name.empty())
          throw std::runtime_error(where(l.number) + "header column " + std::to_string(i + 1) +
                                   " is empty (a comma too many?); the columns are x_m, y_m, turn and t_s");
        if (col == nullptr || *col >= 0)
          throw std::runtime_error(where(l.number) + "header column '" + name + "' " +
                                   (col ? "is given twice" : "is not one of x_m, y_m, turn and t_s"));
        if (col) *col = static_cast<int>(i);
      }
      if (col_x < 0 || col_y < 0)
        throw std::runtime_error(where(l.number) + "the header names no " + (col_x < 0 ? "x_m" : "y_m") +
                                 " column, got '" + l.text + "'");
      width = cells.size();
      continue;
    }
    if (width > 0 ? cells.size() != width : (cells.size() < 2 || cells.size() > 3))
      throw std::runtime_error(where(l.number) + std::to_string(cells.size()) + " values, expected " +
                               (width > 0 ? std::to_string(width) + " as the header names"
                                          : std::string("x_m,y_m[,turn]")) +
                               ", got '" + l.text + "'");
    std::vector<double> values(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (!io::parse_decimal(cells[i], values[i]))
        throw std::runtime_error(where(l.number) + "expected x_m,y_m[,turn] numbers, got '" + l.text + "' ('" +
                                 cells[i] + "' is not a decimal number)");
    const auto at = [](int col) { return static_cast<std::size_t>(col); };
    const bool has_turn = col_turn >= 0 && at(col_turn) < cells.size();
    const double turn = has_turn ? values[at(col_turn)] : 0.0;
    if (!(turn >= 0 && turn <= kMaxTurn && turn == std::floor(turn)))
      throw std::runtime_error(where(l.number) + "turn must be a whole number from 0 to " + std::to_string(kMaxTurn) +
                               ", got '" + cells[at(col_turn)] + "'");
    w.push_back({values[at(col_x)], values[at(col_y)], static_cast<int>(turn)});
  }
  return w;
}

}  // namespace towsim
