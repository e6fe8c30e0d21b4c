// The live linear modes table: one row per mode, its frequency and its shape as a signed bar per joint (scaled to
// the mode's largest component; the joint and the value on hover).

// A signed bar centred on 0: right for a positive component, left for a negative one.
function shapeBar(value, largest, joint) {
  const bar = document.createElement('span'), fill = document.createElement('i');
  bar.className = 'shape-bar';
  bar.title = `${joint}: ${value.toFixed(3)}`;
  const half = (50 * Math.abs(value)) / largest;
  Object.assign(fill.style, { width: `${half}%`, left: value >= 0 ? '50%' : `${50 - half}%` });
  fill.className = value >= 0 ? 'plus' : 'minus';
  bar.append(fill);
  return bar;
}

function modeRow(mode, joints) {
  const tr = document.createElement('tr');
  tr.dataset.frequencyHz = String(mode.frequency_hz);
  const largest = Math.max(...mode.shape.map(Math.abs)) || 1;
  const index = document.createElement('td'), frequency = document.createElement('td'), shape = document.createElement('td');
  index.textContent = String(mode.index);
  frequency.className = 'live-f';
  frequency.textContent = mode.frequency_hz.toFixed(3);
  shape.className = 'shape';
  shape.append(...mode.shape.map((v, i) => shapeBar(v, largest, joints[i]?.name ?? `joint ${i + 1}`)));
  tr.append(index, frequency, shape);
  return tr;
}

// answer: of POST /api/linear_modes, or null (the setup was refused: the reason is beside its field).
export function showLinearModes(table, answer, model) {
  const body = table.tBodies[0];
  if (!answer) {
    const tr = document.createElement('tr');
    tr.innerHTML = '<td colspan="3" class="hint">no linear modes for this setup: see the note beside its field</td>';
    body.replaceChildren(tr);
    return;
  }
  body.replaceChildren(...answer.linear_modes.map((mode) => modeRow(mode, model.joints)));
}
