// A generator point's brake orbit as a closed loop: the result stores half a period (q+ at rest to q- at rest);
// time reversibility gives the way back, q(T - t) = q(t), q'(T - t) = -q'(t).

// {period, t: [s], q: [[rad]], dq: [[rad/s]]} over one full period, from the result's half-period samples.
export function fullOrbit(half, period) {
  const t = [...half.t], q = [...half.q], dq = [...half.dq];
  for (let s = half.t.length - 2; s >= 0; --s) {
    t.push(period - half.t[s]);
    q.push(half.q[s]);
    dq.push(half.dq[s].map((v) => -v));
  }
  return { period, t, q, dq };
}

// The orbit of generator point `index` (the result's `orbits[index]`: {t, q, qd} over half a period, one row per
// sample), or null while the result has no samples for it (points streamed during the computation come without).
export function orbitOf(generator, index) {
  const half = generator?.orbits?.[index], point = generator?.points[index];
  if (!half?.t?.length || !point) return null;
  return fullOrbit({ t: half.t, q: half.q, dq: half.qd }, point.period);
}

// q at time t (looped over the period), linear between samples.
export function poseAt(orbit, t) {
  const tau = ((t % orbit.period) + orbit.period) % orbit.period;
  let lo = 0, hi = orbit.t.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (orbit.t[mid] <= tau) lo = mid; else hi = mid;
  }
  const span = orbit.t[hi] - orbit.t[lo], w = span > 0 ? (tau - orbit.t[lo]) / span : 0;
  return orbit.q[lo].map((v, i) => v + w * (orbit.q[hi][i] - v));
}
