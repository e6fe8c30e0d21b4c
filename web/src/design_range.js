// One variable of the design spec: a fixed number, or a range [lo, hi] set by a two-handle slider within the
// variable's bounds (the joint limits, an element's sigma range) and by two number fields, bound both ways.
// data-field paths are the spec's (sigma_deg[1], sigma_deg[1][0]), so a server error lands beside the right field.

function numberInput(field, step, label) {
  const input = document.createElement('input');
  input.type = 'number';
  input.step = String(step);
  input.dataset.field = field;
  input.id = `design-${field.replace(/\W+/g, '-').replace(/-$/, '')}`; // design-sigma_deg-1-0
  input.setAttribute('aria-label', label);
  return input;
}

function rangeInput(min, max, step, label) {
  const input = document.createElement('input');
  input.type = 'range';
  Object.assign(input, { min: String(min), max: String(max), step: String(step) });
  input.setAttribute('aria-label', label);
  return input;
}

export class DesignRange {
  // field: the spec path of this variable (sigma_deg, sigma_deg[2], q_eq_deg[3]); bounds {min, max, step}; value: the
  // starting fixed value; the lo/hi paths are `${field}[0|1]` unless `rangeFields` names them (a shared sigma range);
  // title: the whole name, where `name` is a short label (a joint's without the robot's prefix).
  constructor({ field, name, title = name, bounds, value, rangeFields = [`${field}[0]`, `${field}[1]`] }) {
    this.bounds = bounds;
    this.el = document.createElement('div');
    this.el.className = 'row design-var';
    const toggle = document.createElement('label');
    this.ranged = document.createElement('input');
    this.ranged.type = 'checkbox';
    this.ranged.className = 'design-ranged';
    this.ranged.title = 'a range to search instead of a fixed value';
    toggle.append(this.ranged, ` ${name}`);
    toggle.title = title; // the whole name where the row is too narrow for it
    this.fixed = numberInput(field, bounds.step, `${name} [deg]`);
    this.fixed.value = String(value);
    this.lo = numberInput(rangeFields[0], bounds.step, `${name} lower end [deg]`);
    this.hi = numberInput(rangeFields[1], bounds.step, `${name} upper end [deg]`);
    this.slider = document.createElement('div');
    this.slider.className = 'dual-range';
    this.track = document.createElement('i');
    this.loHandle = rangeInput(bounds.min, bounds.max, bounds.step, `${name} lower end`);
    this.hiHandle = rangeInput(bounds.min, bounds.max, bounds.step, `${name} upper end`);
    this.slider.append(this.track, this.loHandle, this.hiHandle);
    this.el.append(toggle, this.fixed, this.lo, this.hi, this.slider);
    this.setRange(bounds.min, bounds.max);
    this.ranged.addEventListener('change', () => this.sync());
    for (const [handle, other, isLo] of [[this.loHandle, this.hiHandle, true], [this.hiHandle, this.loHandle, false]]) {
      handle.addEventListener('input', () => {
        // the handles never cross: the one moved stops at the other
        const v = Number(handle.value), w = Number(other.value);
        if (isLo ? v > w : v < w) handle.value = other.value;
        (isLo ? this.lo : this.hi).value = handle.value;
        this.paint();
      });
    }
    for (const [input, handle] of [[this.lo, this.loHandle], [this.hi, this.hiHandle]]) {
      input.addEventListener('input', () => { if (input.value !== '') { handle.value = input.value; this.paint(); } });
    }
    this.sync();
  }

  setRange(lo, hi) {
    this.lo.value = String(lo);
    this.hi.value = String(hi);
    this.loHandle.value = String(lo);
    this.hiHandle.value = String(hi);
    this.paint();
  }

  isRanged() {
    return this.ranged.checked;
  }

  setRanged(on) {
    this.ranged.checked = on;
    this.sync();
  }

  sync() {
    const on = this.ranged.checked;
    this.fixed.hidden = on;
    this.lo.hidden = !on;
    this.hi.hidden = !on;
    this.slider.hidden = !on;
    this.el.classList.toggle('is-ranged', on);
  }

  // The selected part of the track between the handles.
  paint() {
    const span = this.bounds.max - this.bounds.min || 1;
    const at = (x) => `${(100 * (Number(x) - this.bounds.min)) / span}%`;
    this.track.style.left = at(this.loHandle.value);
    this.track.style.right = `calc(100% - ${at(this.hiHandle.value)})`;
  }

  // The spec's value: a number or [lo, hi], as typed (the number check and the server validate).
  value() {
    return this.ranged.checked ? [Number(this.lo.value), Number(this.hi.value)] : Number(this.fixed.value);
  }
}
