// Shows a server error beside the control its `field` names (a JSON path such as sigma_deg, q_eq_deg[2],
// controller.eps), or in the form's own error line when no control matches; nothing is dropped.

// The control for a JSON path: exact match, then the array's first control (q_eq_deg[2] -> q_eq_deg[0] ...),
// then the scalar behind an indexed path (sigma_deg[1] -> sigma_deg).
function controlFor(scope, field) {
  const exact = (name) => scope.querySelector(`[data-field="${CSS.escape(name)}"]:not([hidden])`);
  if (!field) return null;
  const base = field.replace(/\[\d+\]$/, '');
  return exact(field) ?? exact(base) ?? exact(`${base}[0]`) ?? exact(field.split('.')[0]);
}

export function clearErrors(scope, formError) {
  for (const el of scope.querySelectorAll('.field-error')) el.remove();
  for (const el of scope.querySelectorAll('[aria-invalid=true]')) el.removeAttribute('aria-invalid');
  formError.textContent = '';
}

export function showError(scope, error, formError) {
  const control = controlFor(scope, error.field);
  const visible = control && control.offsetParent !== null;
  if (!visible) {
    formError.textContent = `${error.message}${error.field ? ` (${error.field})` : ''}`;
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
}
