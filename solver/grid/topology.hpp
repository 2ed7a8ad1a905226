// SPDX-License-Identifier: MIT
// Index conventions of the C-O grid (documented in grid/README.md): which j is which tip, where
// the wake cut lies, how the y-mirror maps indices. Node indices are 0-based.
#pragma once

namespace rollsim::grid {

struct CoGridTopology {
  int ni = 0;               // streamwise nodes
  int nj = 0;               // nodes around the O (j = 0 and j = nj - 1 coincide)
  int nk = 0;               // nodes from the body to the far field
  int i_trailing_edge = 0;  // the trailing-edge station; i = 0 is the apex singular line
  int quadrant = 0;         // q = (nj - 1) / 4 cells between a symmetry plane and a tip
  int cut_cells = 0;        // wake-cut cells on each side of each tip (tip to sting junction)

  bool operator==(const CoGridTopology&) const = default;

  int j_lower_symmetry() const { return 0; }
  int j_port_tip() const { return quadrant; }
  int j_upper_symmetry() const { return 2 * quadrant; }
  int j_starboard_tip() const { return 3 * quadrant; }

  // The mirror y -> -y maps node j to nj - 1 - j and cell j to nj - 2 - j.
  int mirror_node_j(int j) const { return nj - 1 - j; }
  int mirror_cell_j(int jc) const { return nj - 2 - jc; }

  // Whether the k = 0 face of cell (ic, jc, 0) is on the wake cut behind the trailing edge
  // (and not on the sting or the wing).
  bool is_cut_face(int ic, int jc) const {
    if (ic < i_trailing_edge) return false;
    return near_tip(jc, j_port_tip()) || near_tip(jc, j_starboard_tip());
  }
  // The cell across the wake cut: the k = 0 faces of (ic, jc, 0) and (ic, partner, 0) coincide.
  int cut_partner_cell_j(int jc) const {
    const int tip = near_tip(jc, j_port_tip()) ? j_port_tip() : j_starboard_tip();
    return 2 * tip - 1 - jc;
  }
  // Whether node (i, j, 0) lies on the body (wing or sting) rather than inside the wake cut.
  bool is_wall_node(int i, int j) const {
    if (i <= i_trailing_edge) return true;
    auto inside = [this](int jn, int tip) { return jn > tip - cut_cells && jn < tip + cut_cells; };
    return !inside(j, j_port_tip()) && !inside(j, j_starboard_tip());
  }

 private:
  bool near_tip(int jc, int tip) const { return jc >= tip - cut_cells && jc < tip + cut_cells; }
};

}  // namespace rollsim::grid
