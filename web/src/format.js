// Numbers for display: exponent notation for magnitudes outside [small, large) (0 excepted), else as `plain` writes
// them; each caller passes its own bounds and digits (a table cell, a metric, a plot readout).
export function formatNumber(v, { small = 1e-2, large = 1e4, exponentDigits = 2, plain = (x) => x.toPrecision(3) } = {}) {
  const magnitude = Math.abs(v);
  return v !== 0 && (magnitude < small || magnitude >= large) ? v.toExponential(exponentDigits) : plain(v);
}
