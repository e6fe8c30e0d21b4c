// Shows a server error beside the control its `field` names (a JSON path such as sigma_deg, q_eq_deg[2],
// controller.eps), or in the form's own error line when no control matches; nothing is dropped.

// The visible control for a JSON path: exact match, then the scalar behind an indexed path (sigma_deg[1] ->
// sigma_deg), then the first control inside the path (controller.target -> controller.target.generator, q_eq_deg ->
// q_eq_deg[0]), then the path's first key (initial.energy -> initial).
function controlFor(scope, field) {
  if (!field) return null;
  const visible = (el) => el.offsetParent !== null;
  const controls = [...scope.querySelectorAll('[data-field]')].filter(visible);
  const named = (name) => controls.find((el) => el.dataset.field === name);
  const base = field.replace(/\[\d+\]$/, '');
  return named(field) ?? named(base)
    ?? controls.find((el) => el.dataset.field.startsWith(`${field}.`) || el.dataset.field.startsWith(`${field}[`))
    ?? named(field.split(/[.[]/)[0]);
}

export function clearErrors(scope, formError) {
  for (const el of scope.querySelectorAll('.field-error')) el.remove();
  for (const el of scope.querySelectorAll('[aria-invalid=true]')) el.removeAttribute('aria-invalid');
  formError.textContent = '';
}

export function showError(scope, error, formError) {
  const control = controlFor(scope, error.field);
  if (!control) {
    formError.textContent = `${error.message}${error.field ? ` (${error.field})` : ''}`;
    formError.scrollIntoView({ block: 'nearest' });
    return;
  }
  const note = document.createElement('p');
  note.className = 'field-error';
  note.setAttribute('role', 'alert');
  note.id = `error-${control.id || Math.random().toString(36).slice(2)}`;
  note.textContent = error.message;
  control.setAttribute('aria-invalid', 'true');
  control.setAttribute('aria-describedby', note.id);
  // beside the control: after its row (or after the labelled cell in a grid)
  const anchor = control.closest('.row') ?? control.closest('label') ?? control;
  anchor.after(note);
  note.scrollIntoView({ block: 'nearest' });
}
