// The download links of a job's result files: nnm-<name>-<job>.json or .csv, disabled (no href) while job is null.
import { api } from './api.js';

// links: [[<a> element, 'json' | 'csv']].
export function setResultLinks(job, name, links) {
  for (const [a, extension] of links) {
    a.classList.toggle('disabled', job === null);
    a.setAttribute('aria-disabled', String(job === null));
    if (job === null) { a.removeAttribute('href'); continue; }
    a.href = api.resultUrl(job, extension === 'csv');
    a.download = `nnm-${name}-${job}.${extension}`;
  }
}
