// SPDX-License-Identifier: MIT
// An aerodynamic database's JSON shaped for the page's plots: C_l and C_ldelta against the roll
// angle, per sweep and deflection, and its hysteresis loops as shaded phi windows. uPlot needs
// ascending x, and the down sweep is computed from phi_max downwards, so every series is sorted
// by phi here.

import { colourOf } from './plots.js';

export const CL_OF_PHI = {
  key: 'Cl', title: 'Rolling moment C_l(φ) at δ = 0', xLabel: 'φ [deg]', yLabel: 'C_l',
};
export const CL_DELTA_OF_PHI = {
  key: 'cl_delta', title: 'Elevon effectiveness C_lδ(φ)', xLabel: 'φ [deg]',
  yLabel: 'C_lδ [per rad]',
};
export const POINTS_CL_OF_PHI = {
  key: 'points', title: 'Rolling moment C_l(φ) of the steady points', xLabel: 'φ [deg]',
  yLabel: 'C_l',
};

// The down sweep dashed, so that it stays visible where it lies on the up sweep (everywhere
// outside a hysteresis loop).
const dashOf = (sweep) => (sweep === 'down' ? [6, 4] : undefined);
const SWEEP_COLOUR = { up: colourOf(0), down: colourOf(1) };
const HYSTERESIS_COLOUR = 'rgba(204, 121, 167, 0.2)';

function sortedByPhi(phi, values) {
  const order = phi.map((_, n) => n).sort((a, b) => phi[a] - phi[b]);
  return { x: order.map((n) => phi[n]), y: order.map((n) => values[n]) };
}

// The up and the down sweep of the table's `field` ('cl' at delta = 0, or 'cl_delta').
export function tableSeries(table, field) {
  return ['up', 'down'].map((sweep) => ({
    key: sweep, label: `${sweep} sweep`, colour: SWEEP_COLOUR[sweep], dash: dashOf(sweep),
    ...sortedByPhi(table.phi_deg, table[sweep][field]),
  }));
}

// A database run's points, one C_l series per (deflection, sweep): a colour per deflection, the
// down sweep dashed.
export function pointSeries(points) {
  const deltas = [...new Set(points.map((p) => p.delta_deg))];
  const series = [];
  deltas.forEach((delta, n) => {
    for (const sweep of ['up', 'down']) {
      const mine = points.filter((p) => p.delta_deg === delta && p.sweep === sweep);
      if (mine.length === 0) continue;
      series.push({
        key: `${sweep} ${delta}`, label: `${sweep} δ=${delta}°`, colour: colourOf(n),
        dash: dashOf(sweep), ...sortedByPhi(mine.map((p) => p.phi_deg), mine.map((p) => p.Cl)),
      });
    }
  });
  return series;
}

// A loop open at one end (null) runs to the table's edge there.
export function hysteresisBands(hysteresis, phi) {
  return hysteresis.map((h) => ({
    start: h.phi_low_deg ?? Math.min(...phi),
    end: h.phi_high_deg ?? Math.max(...phi),
    label: `loop, |ΔC_l| ≤ ${Number(h.max_cl_difference.toPrecision(2))}`,
    colour: HYSTERESIS_COLOUR,
  }));
}
