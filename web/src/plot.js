// A small canvas 2D plot: axes with "nice" ticks, labels, legend, lines, scatter, rectangles and picking.
// Series: {type: 'line'|'scatter'|'rect', x: [...], y: [...], color, label, width, dash, radius, pickable, fill}.
// A rect series uses x = [x0, x1], y = [y0, y1].
import { formatNumber } from './format.js';

const PAD = { left: 52, right: 12, top: 22, bottom: 36 };

// A hovered point's coordinates: 3 decimals, or 4 significant figures in exponent notation.
const readout = (v) => formatNumber(v, { small: 1e-3, exponentDigits: 3, plain: (x) => x.toFixed(3) });

// Tick step of 1, 2 or 5 times a power of ten giving about `count` ticks over span.
function niceStep(span, count) {
  const raw = span / Math.max(count, 1), p = 10 ** Math.floor(Math.log10(raw)), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function formatTick(v, step) {
  if (Math.abs(v) < step * 1e-6) return '0';
  const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  if (Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0)) return v.toExponential(1);
  return v.toFixed(Math.min(digits, 6));
}

function extent(series, key) {
  let lo = Infinity, hi = -Infinity;
  for (const s of series) {
    if (s.ignoreExtent) continue;
    for (const v of s[key]) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  }
  if (lo === Infinity) return [0, 1];
  if (hi - lo < 1e-12) { const d = Math.abs(lo) * 0.1 || 1; return [lo - d, hi + d]; }
  const margin = (hi - lo) * 0.06;
  return [lo - margin, hi + margin];
}

export class Plot {
  constructor(canvas, { xLabel = '', yLabel = '', title = '', equalAspect = false, emptyText = 'no data yet' } = {}) {
    this.canvas = canvas;
    this.options = { xLabel, yLabel, title, equalAspect, emptyText };
    this.series = [];
    this.xRange = null;
    this.yRange = null;
    this.pickHandler = null;
    new ResizeObserver(() => this.draw()).observe(canvas);
    canvas.addEventListener('click', (event) => this.pick(event));
    canvas.addEventListener('mousemove', (event) => this.hover(event));
  }

  // Replaces the data; ranges default to the data's extent (null) and may be fixed [lo, hi].
  set(series, { xRange = null, yRange = null } = {}) {
    this.series = series;
    this.xRange = xRange;
    this.yRange = yRange;
    this.draw();
  }

  onPick(handler) {
    this.pickHandler = handler;
    this.canvas.style.cursor = 'crosshair';
  }

  // Number of drawable data points (what the browser test reads through data-points; the boxes through data-boxes).
  pointCount() {
    return this.series.filter((s) => s.type !== 'rect' && !s.marker).reduce((n, s) => n + s.x.length, 0);
  }

  layout() {
    const rect = this.canvas.getBoundingClientRect();
    const width = Math.max(rect.width, 10), height = Math.max(rect.height, 10);
    let [x0, x1] = this.xRange ?? extent(this.series, 'x');
    let [y0, y1] = this.yRange ?? extent(this.series, 'y');
    const plotW = width - PAD.left - PAD.right, plotH = height - PAD.top - PAD.bottom;
    // room above the data for the legend, unless the range is fixed
    const legendH = this.legendLines(plotW).length * 15 + 6;
    if (!this.yRange && this.series.some((s) => s.label)) y1 += (y1 - y0) * legendH / Math.max(plotH - legendH, 1);
    if (this.options.equalAspect) {
      // same data units per pixel on both axes, so angles and boxes look as they are
      const scale = Math.max((x1 - x0) / plotW, (y1 - y0) / plotH);
      const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
      [x0, x1] = [cx - scale * plotW / 2, cx + scale * plotW / 2];
      [y0, y1] = [cy - scale * plotH / 2, cy + scale * plotH / 2];
    }
    return {
      width, height, x0, x1, y0, y1,
      px: (x) => PAD.left + (x - x0) / (x1 - x0) * plotW,
      py: (y) => PAD.top + (1 - (y - y0) / (y1 - y0)) * plotH,
      plotW, plotH,
    };
  }

  draw() {
    const canvas = this.canvas, ratio = window.devicePixelRatio || 1;
    const L = this.layout();
    if (canvas.width !== Math.round(L.width * ratio) || canvas.height !== Math.round(L.height * ratio)) {
      canvas.width = Math.round(L.width * ratio);
      canvas.height = Math.round(L.height * ratio);
    }
    const g = canvas.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, L.width, L.height);
    canvas.dataset.points = String(this.pointCount());
    const labels = (type) => this.series.filter((s) => s.type === type && s.label).map((s) => s.label).join(',');
    canvas.dataset.boxes = labels('rect'); // the legend's entries by kind, for the browser test
    canvas.dataset.lines = labels('line');
    canvas.dataset.marks = labels('scatter');
    canvas.dataset.axes = `${this.options.xLabel} | ${this.options.yLabel}`; // the labels drawn, for the browser test
    const style = getComputedStyle(canvas);
    const ink = style.getPropertyValue('--plot-ink').trim() || '#ddd';
    const faint = style.getPropertyValue('--plot-grid').trim() || '#333';
    g.font = '11px system-ui, sans-serif';

    // grid and ticks
    const xStep = niceStep(L.x1 - L.x0, L.plotW / 70), yStep = niceStep(L.y1 - L.y0, L.plotH / 40);
    g.strokeStyle = faint; g.fillStyle = ink; g.lineWidth = 1;
    g.textAlign = 'center'; g.textBaseline = 'top';
    for (let x = Math.ceil(L.x0 / xStep) * xStep; x <= L.x1; x += xStep) {
      const px = Math.round(L.px(x)) + 0.5;
      g.beginPath(); g.moveTo(px, PAD.top); g.lineTo(px, PAD.top + L.plotH); g.stroke();
      g.fillText(formatTick(x, xStep), px, PAD.top + L.plotH + 4);
    }
    g.textAlign = 'right'; g.textBaseline = 'middle';
    for (let y = Math.ceil(L.y0 / yStep) * yStep; y <= L.y1; y += yStep) {
      const py = Math.round(L.py(y)) + 0.5;
      g.beginPath(); g.moveTo(PAD.left, py); g.lineTo(PAD.left + L.plotW, py); g.stroke();
      g.fillText(formatTick(y, yStep), PAD.left - 4, py);
    }
    g.strokeStyle = ink;
    g.strokeRect(PAD.left + 0.5, PAD.top + 0.5, L.plotW, L.plotH);

    // labels
    g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText(this.options.xLabel, PAD.left + L.plotW / 2, L.height - 2);
    g.save(); g.translate(11, PAD.top + L.plotH / 2); g.rotate(-Math.PI / 2);
    g.textBaseline = 'middle'; g.fillText(this.options.yLabel, 0, 0); g.restore();
    g.textAlign = 'left'; g.textBaseline = 'top'; g.font = '600 12px system-ui, sans-serif';
    g.fillText(this.options.title, PAD.left, 4);
    g.font = '11px system-ui, sans-serif';

    // data, clipped to the plot area
    g.save();
    g.beginPath(); g.rect(PAD.left, PAD.top, L.plotW, L.plotH); g.clip();
    for (const s of this.series) this.drawSeries(g, L, s);
    g.restore();

    if (this.pointCount() === 0) {
      g.fillStyle = ink; g.textAlign = 'center'; g.textBaseline = 'middle';
      g.fillText(this.options.emptyText, PAD.left + L.plotW / 2, PAD.top + L.plotH / 2);
    }
    this.drawLegend(g, L);
  }

  drawSeries(g, L, s) {
    g.strokeStyle = s.color ?? '#4af';
    g.fillStyle = s.color ?? '#4af';
    g.lineWidth = s.width ?? 1.5;
    g.setLineDash(s.dash ?? []);
    if (s.type === 'rect') {
      const [a, b] = s.x.map(L.px), [c, d] = s.y.map(L.py);
      if (s.fill) { g.fillStyle = s.fill; g.fillRect(a, d, b - a, c - d); }
      g.strokeRect(a, d, b - a, c - d);
    } else if (s.type === 'line') {
      g.beginPath();
      let pen = false;
      for (let i = 0; i < s.x.length; ++i) {
        if (!Number.isFinite(s.x[i]) || !Number.isFinite(s.y[i])) { pen = false; continue; }
        const px = L.px(s.x[i]), py = L.py(s.y[i]);
        if (pen) g.lineTo(px, py); else g.moveTo(px, py);
        pen = true;
      }
      g.stroke();
    } else {
      const r = s.radius ?? 2.5;
      for (let i = 0; i < s.x.length; ++i) {
        if (!Number.isFinite(s.x[i]) || !Number.isFinite(s.y[i])) continue;
        g.beginPath(); g.arc(L.px(s.x[i]), L.py(s.y[i]), r, 0, 2 * Math.PI);
        if (s.hollow) g.stroke(); else g.fill();
      }
    }
    g.setLineDash([]);
  }

  // Legend entries' widths and their rows within width plotW: {widths, lines: [[entry index]]}.
  legendLayout(g, plotW) {
    g.font = '11px system-ui, sans-serif';
    const entries = this.series.filter((s) => s.label);
    const widths = entries.map((s) => g.measureText(s.label).width + 30);
    const lines = [[]];
    let lineW = 0;
    entries.forEach((s, i) => {
      if (lineW + widths[i] > plotW - 8 && lines.at(-1).length) { lines.push([]); lineW = 0; }
      lines.at(-1).push(i);
      lineW += widths[i];
    });
    return { widths, lines };
  }

  legendLines(plotW) {
    return this.legendLayout(this.canvas.getContext('2d'), plotW).lines;
  }

  // Legend in the plot's top-right corner, wrapped to the plot's width, on a translucent panel.
  drawLegend(g, L) {
    const entries = this.series.filter((s) => s.label);
    if (!entries.length) return;
    const { widths, lines } = this.legendLayout(g, L.plotW);
    const boxW = Math.max(...lines.map((l) => l.reduce((w, i) => w + widths[i], 0))) + 6, boxH = lines.length * 15 + 4;
    const x0 = PAD.left + L.plotW - boxW - 3, y0 = PAD.top + 3;
    const style = getComputedStyle(this.canvas);
    g.fillStyle = style.getPropertyValue('--plot-legend').trim() || 'rgba(20, 27, 36, 0.85)';
    g.fillRect(x0, y0, boxW, boxH);
    g.textAlign = 'left'; g.textBaseline = 'middle';
    const ink = style.getPropertyValue('--plot-ink').trim() || '#ddd';
    lines.forEach((line, row) => {
      let x = x0 + 5;
      const y = y0 + 9 + row * 15;
      for (const i of line) {
        const s = entries[i];
        g.strokeStyle = s.color; g.fillStyle = s.color; g.lineWidth = 2; g.setLineDash(s.dash ?? []);
        if (s.type === 'scatter') { g.beginPath(); g.arc(x + 8, y, 3, 0, 2 * Math.PI); if (s.hollow) g.stroke(); else g.fill(); }
        else if (s.type === 'rect') { g.strokeRect(x + 1, y - 4, 14, 8); }
        else { g.beginPath(); g.moveTo(x, y); g.lineTo(x + 16, y); g.stroke(); }
        g.setLineDash([]);
        g.fillStyle = ink; g.fillText(s.label, x + 21, y);
        x += widths[i];
      }
    });
  }

  // The data point nearest the mouse among the series that `accept`: {series, index} or null.
  nearest(event, accept) {
    const L = this.layout(), rect = this.canvas.getBoundingClientRect();
    const mx = event.clientX - rect.left, my = event.clientY - rect.top;
    let best = null, bestD = Infinity;
    for (const s of this.series) {
      if (!accept(s)) continue;
      for (let i = 0; i < s.x.length; ++i) {
        const d = (L.px(s.x[i]) - mx) ** 2 + (L.py(s.y[i]) - my) ** 2;
        if (d < bestD) { bestD = d; best = { series: s, index: i }; }
      }
    }
    return best;
  }

  // A click picks the nearest pickable point, wherever it is: calls the handler with (series.pickId, index).
  pick(event) {
    if (!this.pickHandler) return;
    const best = this.nearest(event, (s) => s.pickable);
    if (best) this.pickHandler(best.series.pickId, best.index);
  }

  // The readout of the data point nearest the mouse, as the canvas's tooltip.
  hover(event) {
    const best = this.nearest(event, (s) => s.type !== 'rect' && !s.marker);
    if (!best) { this.canvas.title = ''; return; }
    const { series, index } = best;
    this.canvas.title = `${series.label ? `${series.label}: ` : ''}${this.options.xLabel || 'x'} ${readout(series.x[index])}, `
      + `${this.options.yLabel || 'y'} ${readout(series.y[index])}`;
  }
}
