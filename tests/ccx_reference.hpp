// An independent reference for the finite-element deck: CalculiX (Debian's calculix-ccx, which
// cmake/bootstrap.sh installs) run on a slab written here, in CalculiX's own input format, with
// its 8-node shear-deformable shells (S8R, which CalculiX expands to 20-node bricks through the
// thickness: three-dimensional elasticity, not a plate theory). Nothing of the engine is used.
//
// The slab: spans along x between support lines skewed by `skew_deg` (each through (X_k, 0), at
// the angle to the y axis), width b, free long edges, each span's own thickness; w = 0 along the
// support lines (a hinge: the shells' rotations are free), in plan a statically determinate
// restraint (u, v at one corner, v at the next) so that no in-plane force arises.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ccx {

struct Slab {
  std::vector<double> spans = {20.0}, h = {0.6};  // per span: length (m), thickness (m)
  double b = 10, skew_deg = 0, E = 30e9, nu = 0.2, rho = 2500;
  int nx = 40, ny = 20;  // S8R elements along each span, and across
};

struct Mode {
  double hz = 0;
  bool vertical = false;  // its largest nodal |w| exceeds its largest in-plane displacement
};

inline bool Available() { return std::system("command -v ccx >/dev/null 2>&1") == 0; }

// The slab's mesh, material, sections and supports in CalculiX's input format (everything but
// the step); `id` numbers node (i, j) of the (2 nx spans + 1) x (2 ny + 1) node grid.
inline std::string SlabInput(const Slab& s) {
  const double t = std::tan(s.skew_deg * std::numbers::pi / 180);
  const int spans = static_cast<int>(s.spans.size()), along = s.nx * spans;
  const int cols = 2 * along + 1;
  // x at y = 0 of node column i (2 per element).
  auto column_x = [&](int i) {
    const int k = std::min(i / (2 * s.nx), spans - 1);
    double x0 = 0;
    for (int q = 0; q < k; ++q) x0 += s.spans[q];
    return x0 + s.spans[k] * (i - 2 * s.nx * k) / (2.0 * s.nx);
  };
  auto id = [&](int i, int j) { return j * cols + i + 1; };
  std::ostringstream in;
  in.precision(12);
  in << "*NODE\n";
  for (int j = 0; j <= 2 * s.ny; ++j) {
    for (int i = 0; i <= 2 * along; ++i) {
      if (i % 2 == 1 && j % 2 == 1) continue;  // no node at an element's centre
      const double y = s.b * j / (2 * s.ny), x = column_x(i) + y * t;
      in << id(i, j) << ", " << x << ", " << y << ", 0\n";
    }
  }
  int e = 1;
  for (int k = 0; k < spans; ++k) {
    in << "*ELEMENT, TYPE=S8R, ELSET=SPAN" << k << "\n";
    for (int bj = 0; bj < s.ny; ++bj) {
      for (int bi = k * s.nx; bi < (k + 1) * s.nx; ++bi) {
        const int i = 2 * bi, j = 2 * bj;
        in << e++ << ", " << id(i, j) << ", " << id(i + 2, j) << ", " << id(i + 2, j + 2) << ", "
           << id(i, j + 2) << ", " << id(i + 1, j) << ", " << id(i + 2, j + 1) << ", "
           << id(i + 1, j + 2) << ", " << id(i, j + 1) << "\n";
      }
    }
  }
  in << "*NSET, NSET=SUP\n";
  for (int k = 0; k <= spans; ++k)
    for (int j = 0; j <= 2 * s.ny; ++j) in << id(2 * s.nx * k, j) << ",\n";
  in << "*NSET, NSET=ALL\n";
  for (int j = 0; j <= 2 * s.ny; j += 2)
    for (int i = 0; i <= 2 * along; i += 2) in << id(i, j) << ",\n";
  in << "*MATERIAL, NAME=C\n*ELASTIC\n" << s.E << ", " << s.nu << "\n*DENSITY\n" << s.rho << "\n";
  for (int k = 0; k < spans; ++k)
    in << "*SHELL SECTION, ELSET=SPAN" << k << ", MATERIAL=C\n" << s.h[k] << "\n";
  in << "*BOUNDARY\nSUP, 3, 3\n" << id(0, 0) << ", 1, 2\n" << id(2 * along, 0) << ", 2, 2\n";
  return in.str();
}

// Node (i, j) of the slab's grid: column i (2 per element along), row j (2 per element across).
inline int NodeId(const Slab& s, int i, int j) {
  return j * (2 * s.nx * static_cast<int>(s.spans.size()) + 1) + i + 1;
}

// The slab's lowest `count` modes (vertical and in-plane alike), solved in `dir` (a folder of
// its own); empty if CalculiX failed.
// The lowest `count` modes of a model in CalculiX's input format whose node set ALL the modes
// are printed at (a mode is vertical if its largest |w| there exceeds its largest in-plane
// displacement), solved in `dir`; empty if CalculiX failed.
inline std::vector<Mode> ModelFrequencies(const std::string& model, int count,
                                          const std::string& dir) {
  std::ostringstream in;
  in << model << "*STEP\n*FREQUENCY\n" << count << "\n*NODE PRINT, NSET=ALL\nU\n*END STEP\n";
  std::ofstream(dir + "/modes.inp") << in.str();
  if (std::system(("cd '" + dir + "' && ccx modes >ccx.log 2>&1").c_str()) != 0) return {};
  std::ifstream dat(dir + "/modes.dat");
  std::vector<Mode> modes;
  std::string line;
  bool table = false;
  int block = -1;
  double w = 0, plane = 0;
  auto close_block = [&] {
    if (block >= 0 && block < static_cast<int>(modes.size())) modes[block].vertical = w > plane;
  };
  while (std::getline(dat, line)) {
    if (line.find("E I G E N V A L U E   O U T P U T") != std::string::npos) table = true;
    if (line.find("displacements (vx,vy,vz)") != std::string::npos) {
      close_block();
      ++block, w = 0, plane = 0, table = false;
      continue;
    }
    std::istringstream ls(line);
    if (table) {
      int n = 0;
      double eig = 0, rad = 0, hz = 0, im = 0;
      if (ls >> n >> eig >> rad >> hz >> im) modes.push_back({hz, false});
      continue;
    }
    if (block >= 0) {
      int n = 0;
      double ux = 0, uy = 0, uz = 0;
      if (ls >> n >> ux >> uy >> uz) {
        w = std::max(w, std::abs(uz));
        plane = std::max({plane, std::abs(ux), std::abs(uy)});
      }
    }
  }
  close_block();
  return modes;
}

inline std::vector<Mode> Frequencies(const Slab& s, int count, const std::string& dir) {
  return ModelFrequencies(SlabInput(s), count, dir);
}

// The static deflections w (m, up) at grid nodes `at` (i, j) under a downward force P (N) at grid
// node `load` (i, j); empty if CalculiX failed.
inline std::vector<double> StaticDeflections(const Slab& s, std::pair<int, int> load, double P,
                                             const std::vector<std::pair<int, int>>& at,
                                             const std::string& dir) {
  std::ostringstream in;
  in.precision(12);
  in << SlabInput(s) << "*NSET, NSET=AT\n";
  for (const auto& [i, j] : at) in << NodeId(s, i, j) << ",\n";
  in << "*STEP\n*STATIC\n*CLOAD\n"
     << NodeId(s, load.first, load.second) << ", 3, " << -P
     << "\n*NODE PRINT, NSET=AT\nU\n*END STEP\n";
  std::ofstream(dir + "/static.inp") << in.str();
  if (std::system(("cd '" + dir + "' && ccx static >ccx.log 2>&1").c_str()) != 0) return {};
  std::ifstream dat(dir + "/static.dat");
  std::map<int, double> w;
  std::string line;
  bool block = false;
  while (std::getline(dat, line)) {
    if (line.find("displacements (vx,vy,vz)") != std::string::npos) block = true;
    std::istringstream ls(line);
    int n = 0;
    double ux = 0, uy = 0, uz = 0;
    if (block && (ls >> n >> ux >> uy >> uz)) w[n] = uz;
  }
  std::vector<double> out;
  for (const auto& [i, j] : at) {
    const auto it = w.find(NodeId(s, i, j));
    if (it == w.end()) return {};
    out.push_back(it->second);
  }
  return out;
}

// The lowest `count` vertical frequencies (Hz) of the slab, from its lowest `solve` modes.
inline std::vector<double> VerticalFrequencies(const Slab& s, int count, int solve,
                                               const std::string& dir) {
  std::vector<double> hz;
  for (const Mode& m : Frequencies(s, solve, dir))
    if (m.vertical && static_cast<int>(hz.size()) < count) hz.push_back(m.hz);
  return hz;
}

}  // namespace ccx
