// An independent reference for the finite-element girder deck: CalculiX (Debian's calculix-ccx)
// run on the deck written here as a three-dimensional solid, slab and webs alike of 20-node
// bricks (C3D20R): three-dimensional elasticity, no plate or beam theory, the webs joined to the
// slab by shared nodes. Nothing of the engine is used.
//
// The deck: span L along x, width b, a slab of thickness t (mid-plane z = 0) over webs of width
// bw and depth d below it on the axes `webs`; bricks of L / nx along x, 0.4 m across (the webs'
// faces on the grid: every axis and face a multiple of 0.2 m from y = 0), one through the slab,
// three down a web. Each girder rests at both ends on a bearing under its web (its soffit's nodes
// across the web's width held vertically: a point support is singular in a solid and its
// deflection grows without bound as the mesh is refined); in plan a statically determinate
// restraint (u, v at the first bearing's axis node, v at the last span end's), so no in-plane
// force arises. Measured: nx 50 against 100 moves the girders' deflections under a 100 kN load by
// less than 0.2 % of the largest.
#pragma once

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ccx_reference.hpp"

namespace ccx {

struct GirderDeck {
  double L = 25, b = 10, t = 0.2, bw = 0.4, d = 1.2, E = 30e9, nu = 0.2, rho = 2500;
  std::vector<double> webs = {1, 3, 5, 7, 9};
  int nx = 50;
  // Diaphragm walls the webs' depth across the whole width, one brick thick along x: the first
  // and last bricks (x 0 to L / nx, L - L / nx to L) and the one after mid-span (L / 2 to
  // L / 2 + L / nx).
  bool diaphragms = false;
  static constexpr double kDy = 0.4;  // brick width across
  int ny() const { return static_cast<int>(std::lround(b / kDy)); }
  static constexpr int kWebLayers = 3;
  // The node lattice: (2 nx + 1) x (2 ny + 1) x (2 kWebLayers + 3) points at half-bricks.
  double X(int i) const { return L * i / (2.0 * nx); }
  double Y(int j) const { return b * j / (2.0 * ny()); }
  double Z(int k) const {
    return k < 2 * kWebLayers ? -t / 2 - d + d * k / (2.0 * kWebLayers)
                              : -t / 2 + (k - 2 * kWebLayers) * t / 2;
  }
  int Id(int i, int j, int k) const { return (k * (2 * ny() + 1) + j) * (2 * nx + 1) + i + 1; }
  int Row(double y) const { return static_cast<int>(std::lround(y / (kDy / 2))); }
  int TopLayer() const { return 2 * kWebLayers + 2; }  // z = t / 2
  int SlabBottom() const { return 2 * kWebLayers; }    // z = -t / 2
  bool UnderWeb(int brick_j) const {
    const double yc = (brick_j + 0.5) * kDy;
    for (double w : webs)
      if (std::abs(yc - w) < bw / 2) return true;
    return false;
  }
};

// The deck in CalculiX's input format (everything but the step); node set ALL: every node.
inline std::string GirderDeckInput(const GirderDeck& s) {
  const int nx = s.nx, ny = s.ny(), nz = GirderDeck::kWebLayers;
  std::map<int, std::array<int, 3>> used;
  std::vector<std::vector<int>> bricks;
  for (int bi = 0; bi < nx; ++bi)
    for (int bj = 0; bj < ny; ++bj)
      for (int bk = 0; bk <= nz; ++bk) {
        const bool wall = s.diaphragms && (bi == 0 || bi == nx / 2 || bi == nx - 1);
        if (bk < nz && !s.UnderWeb(bj) && !wall) continue;
        const int i = 2 * bi, j = 2 * bj, k = 2 * bk;
        // C3D20's order: the corners of the bottom face and of the top (counter-clockwise from
        // above), the bottom's mid-edges, the top's, then the vertical edges' middles.
        const int p[20][3] = {
            {i, j, k},         {i + 2, j, k},         {i + 2, j + 2, k},     {i, j + 2, k},
            {i, j, k + 2},     {i + 2, j, k + 2},     {i + 2, j + 2, k + 2}, {i, j + 2, k + 2},
            {i + 1, j, k},     {i + 2, j + 1, k},     {i + 1, j + 2, k},     {i, j + 1, k},
            {i + 1, j, k + 2}, {i + 2, j + 1, k + 2}, {i + 1, j + 2, k + 2}, {i, j + 1, k + 2},
            {i, j, k + 1},     {i + 2, j, k + 1},     {i + 2, j + 2, k + 1}, {i, j + 2, k + 1}};
        std::vector<int> ids;
        for (const auto& q : p) {
          const int id = s.Id(q[0], q[1], q[2]);
          used[id] = {q[0], q[1], q[2]};
          ids.push_back(id);
        }
        bricks.push_back(ids);
      }
  std::ostringstream in;
  in.precision(12);
  in << "*NODE\n";
  for (const auto& [id, q] : used)
    in << id << ", " << s.X(q[0]) << ", " << s.Y(q[1]) << ", " << s.Z(q[2]) << "\n";
  in << "*ELEMENT, TYPE=C3D20R, ELSET=DECK\n";
  for (std::size_t e = 0; e < bricks.size(); ++e) {
    in << e + 1;
    for (std::size_t a = 0; a < 20; ++a) in << (a == 15 ? ",\n" : ", ") << bricks[e][a];
    in << "\n";
  }
  in << "*NSET, NSET=ALL\n";
  for (const auto& entry : used) in << entry.first << ",\n";
  in << "*NSET, NSET=SUP\n";
  for (double w : s.webs)
    for (int i : {0, 2 * nx})
      for (int j = 0; j <= 2 * ny; ++j)
        if (std::abs(s.Y(j) - w) <= s.bw / 2 + 1e-9) in << s.Id(i, j, 0) << ",\n";
  in << "*MATERIAL, NAME=C\n*ELASTIC\n" << s.E << ", " << s.nu << "\n*DENSITY\n" << s.rho << "\n";
  in << "*SOLID SECTION, ELSET=DECK, MATERIAL=C\n";
  const int j1 = s.Row(s.webs.front());
  in << "*BOUNDARY\nSUP, 3, 3\n"
     << s.Id(0, j1, 0) << ", 1, 2\n"
     << s.Id(2 * nx, j1, 0) << ", 2, 2\n";
  return in.str();
}

struct GirderStatics {
  std::vector<double> w;       // per web: the deflection (m, up) at mid-span on its axis
  std::vector<double> ra, rb;  // per web: its bearings' upward forces (N) at x = 0, L
};

// A downward force P (N) on the slab's top at (L / 2, y): the girders' mid-span deflections (the
// mean of the slab's top and bottom faces on each axis: the mid-plane's node is a brick face's
// centre, which a 20-node brick lacks) and the bearings' reactions; empty if CalculiX failed.
inline GirderStatics GirderDeckStatics(const GirderDeck& s, double y, double P,
                                       const std::string& dir) {
  std::ostringstream in;
  in << GirderDeckInput(s) << "*NSET, NSET=AT\n";
  for (double w : s.webs)
    for (int k : {s.TopLayer(), s.SlabBottom()}) in << s.Id(s.nx, s.Row(w), k) << ",\n";
  in << "*STEP\n*STATIC\n*CLOAD\n"
     << s.Id(s.nx, s.Row(y), s.TopLayer()) << ", 3, " << -P
     << "\n*NODE PRINT, NSET=AT\nU\n*NODE PRINT, NSET=SUP\nRF\n*END STEP\n";
  std::ofstream(dir + "/girders.inp") << in.str();
  if (std::system(("cd '" + dir + "' && ccx girders >ccx.log 2>&1").c_str()) != 0) return {};
  std::ifstream dat(dir + "/girders.dat");
  std::map<int, double> uz, fz;
  std::string line;
  int block = 0;  // 1: displacements, 2: forces
  while (std::getline(dat, line)) {
    if (line.find("displacements (vx,vy,vz)") != std::string::npos) block = 1;
    if (line.find("forces (fx,fy,fz)") != std::string::npos) block = 2;
    std::istringstream ls(line);
    int n = 0;
    double x = 0, yy = 0, z = 0;
    if (block && (ls >> n >> x >> yy >> z)) (block == 1 ? uz : fz)[n] = z;
  }
  GirderStatics out;
  for (double w : s.webs) {
    const int top = s.Id(s.nx, s.Row(w), s.TopLayer()),
              bottom = s.Id(s.nx, s.Row(w), s.SlabBottom());
    if (!uz.count(top) || !uz.count(bottom)) return {};
    out.w.push_back(0.5 * (uz[top] + uz[bottom]));
    for (int end = 0; end < 2; ++end) {
      double r = 0;
      for (int j = 0; j <= 2 * s.ny(); ++j)
        if (std::abs(s.Y(j) - w) <= s.bw / 2 + 1e-9) r += fz[s.Id(end == 0 ? 0 : 2 * s.nx, j, 0)];
      (end == 0 ? out.ra : out.rb).push_back(r);
    }
  }
  return out;
}

// The lowest `count` vertical frequencies (Hz) of the deck, from its lowest `solve` modes.
inline std::vector<double> GirderDeckFrequencies(const GirderDeck& s, int count, int solve,
                                                 const std::string& dir) {
  std::vector<double> hz;
  for (const Mode& m : ModelFrequencies(GirderDeckInput(s), solve, dir))
    if (m.vertical && static_cast<int>(hz.size()) < count) hz.push_back(m.hz);
  return hz;
}

}  // namespace ccx
