// The summary table and the configuration, from the data the report was written with.
function cell(tag, text) {
  const e = document.createElement(tag);
  e.textContent = text;
  return e;
}

export function summaryTable(el, sections) {
  const grid = document.createElement('div');
  grid.className = 'summary-grid';
  for (const sec of sections) {
    if (!sec.rows || sec.rows.length === 0) continue;
    const table = document.createElement('table');
    table.className = 'summary';
    const head = document.createElement('tr');
    const th = cell('th', sec.title);
    th.colSpan = 2;
    head.appendChild(th);
    table.appendChild(head);
    for (const [label, value] of sec.rows) {
      const tr = document.createElement('tr');
      tr.appendChild(cell('td', label));
      tr.appendChild(cell('td', value));
      table.appendChild(tr);
    }
    grid.appendChild(table);
  }
  el.appendChild(grid);
}

export function configText(el, text, warnings) {
  let t = text && text.length > 0 ? text : '# This run wrote no config.yaml (runs before the report existed).\n';
  const kinds = Object.keys(warnings || {});
  if (kinds.length > 0) t += '\n# warnings during the run:\n' + kinds.map((k) => `#   ${k}: ${warnings[k]}`).join('\n') + '\n';
  el.textContent = t;
}
