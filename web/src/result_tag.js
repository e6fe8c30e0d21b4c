// The line above a result that says which setup it belongs to (job, model, setup), and marks it once the form on
// screen asks for something else: a result is never shown as if it were the form's when it is not.

// "David-like arm, candidate 1" or "David-like arm, sigma 5 deg, q_eq -26/9/7.5/79 deg": the model box's request fields.
export function setupLabel(fields, modelName) {
  if (fields.preset) return `${modelName}, ${fields.preset}`;
  const list = (v) => (Array.isArray(v) ? v.join('/') : String(v));
  const eq = fields.q_eq_deg ? `q_eq ${list(fields.q_eq_deg)}` : `theta ${list(fields.theta_deg)}`;
  return `${modelName}, sigma ${list(fields.sigma_deg)} deg, ${eq} deg`;
}

export class ResultTag {
  constructor(el) {
    this.el = el;
    this.key = null;
  }

  clear() {
    this.el.replaceChildren();
    this.el.classList.remove('stale');
    this.key = null;
  }

  // text: the setup; key: the request's JSON, compared with the form's by check(); null for a result opened from the
  // history (its request is not the form's).
  show(prefix, text, key) {
    this.key = key;
    const head = document.createElement('strong');
    head.textContent = prefix;
    const note = document.createElement('span');
    note.className = 'stale-note';
    this.el.replaceChildren(head, ` ${text}`, note);
    this.check(key === null ? '' : key);
  }

  // Marks the result when the form's request (its JSON) differs from the one it was computed for.
  check(formKey) {
    if (!this.el.firstChild) return;
    const stale = this.key === null || formKey !== this.key;
    this.el.classList.toggle('stale', stale);
    this.el.querySelector('.stale-note').textContent = !stale ? ''
      : this.key === null ? ' (opened from the history: the form may say otherwise)' : ' (the form has changed since: run again for its result)';
  }
}
