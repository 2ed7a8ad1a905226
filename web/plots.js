// SPDX-License-Identifier: MIT
// Overlaid plots on uPlot (the global `uPlot` of vendor/uPlot.iife.min.js): one plot per
// quantity, one series per run (or per sweep of a database), with optional shaded windows of x
// (the classified equilibria in tau, the hysteresis loops in phi). A plot is rebuilt only when
// its set of series changes; new rows only replace its data.

/* global uPlot */

// Okabe-Ito, distinguishable with the common colour-vision deficiencies.
export const PALETTE = ['#0072b2', '#d55e00', '#009e73', '#cc79a7', '#e69f00', '#56b4e9',
  '#000000', '#f0e442'];

export function colourOf(index) {
  return PALETTE[index % PALETTE.length];
}

const BAND_COLOURS = {
  settled: 'rgba(0, 158, 115, 0.16)',
  converging: 'rgba(0, 114, 178, 0.14)',
  diverging: 'rgba(213, 94, 0, 0.16)',
  departed: 'rgba(213, 94, 0, 0.22)',
};
const OTHER_BAND = 'rgba(120, 120, 120, 0.14)';

const HEIGHT = 240;

function plotWidth(container) {
  return Math.max(240, Math.floor(container.clientWidth || 480));
}

// Shades each band over the plotting area, before the series are drawn, with its label in
// staggered rows so that adjacent windows stay readable, and moved left where it would run past
// the plot's right edge.
function drawBands(u, bands) {
  const { ctx, bbox } = u;
  const dpr = window.devicePixelRatio || 1;
  ctx.save();
  ctx.font = `${Math.round(11 * dpr)}px sans-serif`;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  bands.forEach((band, n) => {
    const a = u.valToPos(band.start, 'x', true);
    const b = u.valToPos(band.end, 'x', true);
    const left = Math.max(bbox.left, Math.min(a, b));
    const right = Math.min(bbox.left + bbox.width, Math.max(a, b, Math.min(a, b) + 2 * dpr));
    if (!(right > left)) return;
    ctx.fillStyle = band.colour || BAND_COLOURS[band.classification] || OTHER_BAND;
    // The end window often spans most of the run: lighter, with its edges dashed, so that the
    // hold windows inside it stay visible.
    ctx.globalAlpha = band.kind === 'end' ? 0.45 : 1;
    ctx.fillRect(left, bbox.top, right - left, bbox.height);
    ctx.globalAlpha = 1;
    if (band.kind === 'end') {
      ctx.strokeStyle = '#777';
      ctx.setLineDash([4 * dpr, 3 * dpr]);
      ctx.strokeRect(left, bbox.top, right - left, bbox.height);
      ctx.setLineDash([]);
    }
    ctx.fillStyle = '#333';
    const x = Math.max(bbox.left, Math.min(left + 3 * dpr,
      bbox.left + bbox.width - ctx.measureText(band.label).width - 3 * dpr));
    ctx.fillText(band.label, x, bbox.top + (13 + 13 * (n % 3)) * dpr);
  });
  ctx.restore();
}

// uPlot's default tick labels have at most three decimals, which makes a narrow range such as
// C_ldelta's (0.1883 to 0.1899) read 0.189, 0.189, 0.19: as many decimals as the tick spacing has.
function tickLabels(u, ticks, axis, space, spacing) {
  const [mantissa, exponent] = spacing.toExponential(3).split('e');
  const decimals = mantissa.replace(/\.?0+$/, '').split('.')[1]?.length ?? 0;
  const digits = Math.min(20, Math.max(0, decimals - Number(exponent)));
  return ticks.map((v) => (v === null ? '' : v.toFixed(digits)));
}

// uPlot's default y axis width, widened to the longest tick label (a long one would run into the
// axis label). uPlot asks again on each layout cycle: keeping the first answer lets it settle.
const Y_AXIS_SIZE = 50;

function yAxisSize(u, values, axis, cycle) {
  if (cycle > 1) return u.axes[axis]._size;
  const longest = (values || []).reduce((a, v) => (v.length > a.length ? v : a), '');
  u.ctx.font = u.axes[axis].font[0];
  return Math.max(Y_AXIS_SIZE, Math.ceil(u.axes[axis].ticks.size + u.axes[axis].gap +
    u.ctx.measureText(longest).width / (window.devicePixelRatio || 1)));
}

export class OverlayPlot {
  // options: {title, xLabel (default τ), yLabel, spanGaps}
  constructor(container, options) {
    this.container = container;
    this.options = options;
    this.plot = null;
    this.signature = '';
    this.bands = [];
    this.resizer = new ResizeObserver(() => this.resize());
    this.resizer.observe(container);
  }

  // series: [{key, label, colour, dash, x: [...] ascending, y: [...]}]; bands: [{start, end,
  // label, classification or colour, kind}].
  update(series, bands = []) {
    this.bands = bands;
    const signature = JSON.stringify(series.map((s) => [s.key, s.label, s.colour, s.dash]));
    const data = series.length > 0
      ? uPlot.join(series.map((s) => [s.x, s.y]))
      : [[]];
    if (!this.plot || signature !== this.signature) {
      this.build(series, data);
      this.signature = signature;
    } else {
      this.plot.setData(data);
    }
  }

  build(series, data) {
    if (this.plot) this.plot.destroy();
    const xLabel = this.options.xLabel || 'τ';
    const opts = {
      title: this.options.title,
      width: plotWidth(this.container),
      height: HEIGHT,
      scales: { x: { time: false } },
      axes: [{ label: xLabel, values: tickLabels },
        { label: this.options.yLabel, values: tickLabels, size: yAxisSize }],
      series: [
        { label: xLabel },
        ...series.map((s) => ({
          label: s.label,
          stroke: s.colour,
          dash: s.dash,
          width: 1.5,
          spanGaps: this.options.spanGaps !== false,
        })),
      ],
      hooks: { drawClear: [(u) => drawBands(u, this.bands)] },
    };
    this.plot = new uPlot(opts, data, this.container);
  }

  resize() {
    if (this.plot) this.plot.setSize({ width: plotWidth(this.container), height: HEIGHT });
  }

  destroy() {
    this.resizer.disconnect();
    if (this.plot) this.plot.destroy();
    this.plot = null;
  }
}

// The quantities of a roll history the study and run pages plot, by their history-row fields.
export const HISTORY_QUANTITIES = [
  { key: 'phi', field: 'phi_deg', title: 'Roll angle φ(τ)', yLabel: 'φ [deg]' },
  { key: 'dphi', field: 'dphi_dtau', title: 'Roll rate dφ/dτ', yLabel: 'dφ/dτ [rad per unit τ]' },
  { key: 'Cl', field: 'Cl', title: 'Rolling moment C_l(τ)', yLabel: 'C_l' },
  { key: 'delta', field: 'delta_deg', title: 'Elevon deflection δ(τ)', yLabel: 'δ [deg]' },
];
