// The impact plate's default place: just above the palm's lowest point on the target mode's orbit, as the study
// placed it (a plate above that point is inside the arm's swing: the run stops at once).

const CLEARANCE_M = 0.01;

// {z_m, low_m, p_xy} for generator `generator` at the point nearest energy_J, or null while the modes result has no
// orbit samples for it. The result stores half a period, q+ to q-: by time reversal it holds the whole loop's palm path.
export function plateAboveOrbit(modesResult, generator, energy_J) {
  const g = modesResult?.generators?.find((x) => x.index === generator);
  if (!g?.points?.length || !Number.isFinite(energy_J)) return null;
  const nearest = g.points.reduce((best, p, i) => (Math.abs(p.energy - energy_J) < Math.abs(g.points[best].energy - energy_J) ? i : best), 0);
  const palm = g.orbits?.[nearest]?.palm;
  if (!palm?.length) return null;
  const low = palm.reduce((a, p) => (p[2] < a[2] ? p : a), palm[0]);
  return { z_m: low[2] + CLEARANCE_M, low_m: low[2], p_xy: [low[0], low[1]] };
}
