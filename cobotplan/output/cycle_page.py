"""The cycle page: one self-contained HTML file, offline, of the whole production cycle.

plotly.js comes from the installed plotly package (`plotly.offline.get_plotlyjs()`), inlined at run
time: nothing third-party is copied into the repository and nothing is fetched when the page opens.
The script below is ours: it draws the cell (mesh3d), the paths coloured by speed (scatter3d) and the
tool, and moves the tool along the optimal cycle in real time or faster.
"""
import json
from dataclasses import dataclass


@dataclass(frozen=True)
class CycleScene:
    """What the page's script reads (JSON-ready): shapes, points, per method the moves' samples."""

    data: dict


def scene_json(scene: CycleScene) -> str:
    return json.dumps(scene.data, sort_keys=True, separators=(",", ":"))

_SCRIPT = r"""
const S = JSON.parse(document.getElementById('scene').textContent);
const status = document.getElementById('status');
window.addEventListener('error', e => { status.textContent = 'error: ' + e.message; });
const COLOURS = {obstacle: '#8d99ae', safety_area: '#ef476f', robot: '#ffd166'};
const primary = Object.keys(S.methods).includes('optimal') ? 'optimal' : Object.keys(S.methods)[0];
const moves = S.methods[primary];
let t0 = 0;
for (const m of moves) { m.t0 = t0; t0 += m.t[m.t.length - 1]; }
const cycle = t0;
const traces = [];
S.shapes.forEach(s => traces.push({type: 'mesh3d', name: s.name, x: s.x, y: s.y, z: s.z, i: s.i, j: s.j, k: s.k,
  color: COLOURS[s.role] || '#8d99ae', opacity: s.role === 'safety_area' ? 0.12 : (s.role === 'robot' ? 0.15 : 0.45),
  flatshading: true, hoverinfo: 'name', showlegend: false}));
const areaTrace = {};
S.shapes.forEach((s, k) => { if (s.role === 'safety_area') areaTrace[s.name] = k; });
traces.push({type: 'scatter3d', mode: 'markers+text', x: S.points.x, y: S.points.y, z: S.points.z,
  text: S.points.name, textposition: 'top center', marker: {size: 3, color: '#073b4c'}, name: 'points',
  hoverinfo: 'text', showlegend: false});
const pathTraces = {};
Object.entries(S.methods).forEach(([method, ms], n) => {
  pathTraces[method] = [];
  ms.forEach((m, k) => {
    pathTraces[method].push(traces.length);
    traces.push({type: 'scatter3d', mode: 'lines', x: m.x, y: m.y, z: m.z, name: method + ' ' + m.move,
      visible: method === primary ? true : 'legendonly', showlegend: k === 0, legendgroup: method,
      line: {width: method === primary ? 6 : 3, color: m.v, colorscale: 'Viridis', cmin: 0, cmax: S.v_max,
             showscale: method === primary && k === 0, colorbar: {title: {text: 'speed [m/s]'}}},
      hovertemplate: method + ' ' + m.move + '<br>v %{line.color:.4f} m/s<extra></extra>'});
  });
});
const tool = traces.length;
traces.push({type: 'scatter3d', mode: 'markers', x: [moves[0].x[0]], y: [moves[0].y[0]], z: [moves[0].z[0]],
  marker: {size: 7, color: '#ef476f', line: {color: '#000', width: 1}}, name: 'tool', showlegend: false});
const arm = moves[0].arm_x ? traces.length : -1;   // the arm's skeleton: base, joint origins, tool point
if (arm >= 0) traces.push({type: 'scatter3d', mode: 'lines+markers', x: moves[0].arm_x[0], y: moves[0].arm_y[0],
  z: moves[0].arm_z[0], line: {width: 10, color: '#118ab2'}, marker: {size: 4, color: '#073b4c'}, name: 'arm',
  hoverinfo: 'skip', showlegend: false});
const VIEWS = {iso: {eye: {x: 1.5, y: -1.5, z: 1.1}}, top: {eye: {x: 0, y: 0, z: 2.4}, up: {x: 0, y: 1, z: 0}},
  front: {eye: {x: 0, y: -2.4, z: 0.3}}};
const layout = {margin: {l: 0, r: 0, t: 0, b: 0}, paper_bgcolor: '#fff',
  scene: {aspectmode: 'data', camera: VIEWS.iso, xaxis: {title: {text: 'x [m]'}}, yaxis: {title: {text: 'y [m]'}},
          zaxis: {title: {text: 'z [m]'}}}, legend: {x: 0, y: 1}};
const slider = document.getElementById('time');
slider.max = cycle.toFixed(3);
const select = document.getElementById('move');
moves.forEach((m, k) => { const o = document.createElement('option'); o.value = k; o.textContent = m.move; select.appendChild(o); });
Object.keys(S.methods).forEach(method => {
  const label = document.createElement('label');
  const box = document.createElement('input');
  box.type = 'checkbox'; box.checked = method === primary; box.dataset.method = method;
  box.addEventListener('change', () => Plotly.restyle('view', {visible: box.checked ? true : 'legendonly'}, pathTraces[method]));
  label.appendChild(box); label.appendChild(document.createTextNode(' ' + method + ' '));
  document.getElementById('methods').appendChild(label);
});
let now = 0, playing = false, last = null, area = null;
function locate(tc) {
  let k = 0;
  while (k < moves.length - 1 && tc >= moves[k].t0 + moves[k].t[moves[k].t.length - 1]) k++;
  const m = moves[k], local = Math.max(0, tc - m.t0);
  let lo = 0, hi = m.t.length - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (m.t[mid] <= local) lo = mid; else hi = mid; }
  return [k, lo];
}
function show(tc) {
  now = Math.min(Math.max(tc, 0), cycle);
  const [k, i] = locate(now), m = moves[k];
  Plotly.restyle('view', {x: [[m.x[i]]], y: [[m.y[i]]], z: [[m.z[i]]]}, [tool]);
  if (arm >= 0 && m.arm_x) Plotly.restyle('view', {x: [m.arm_x[i]], y: [m.arm_y[i]], z: [m.arm_z[i]]}, [arm]);
  if (m.safety_area !== area) {
    Object.entries(areaTrace).forEach(([name, idx]) => Plotly.restyle('view', {opacity: name === m.safety_area ? 0.35 : 0.06}, [idx]));
    area = m.safety_area;
  }
  slider.value = now.toFixed(3);
  select.value = k;
  const near = m.nearest[i] === null ? '-' : S.shapes[m.nearest[i]].name;
  const clear = m.clear[i] === null ? '-' : (m.clear[i] * 1000).toFixed(1) + ' mm beyond the margin of ' + near;
  document.getElementById('panel').textContent = `${m.move} (sequence ${m.sequence})  t = ${now.toFixed(2)} s of ${cycle.toFixed(2)} s  ` +
    `v = ${m.v[i].toFixed(4)} m/s  tool clearance ${clear}`;
}
function tick(stamp) {
  if (!playing) return;
  if (last !== null) show(now + (stamp - last) / 1000 * Number(document.getElementById('speed').value));
  last = stamp;
  if (now >= cycle) { playing = false; document.getElementById('play').textContent = 'play'; return; }
  requestAnimationFrame(tick);
}
function play() {
  playing = !playing; last = null;
  document.getElementById('play').textContent = playing ? 'pause' : 'play';
  if (playing) { if (now >= cycle) now = 0; requestAnimationFrame(tick); }
}
document.getElementById('play').addEventListener('click', play);
slider.addEventListener('input', () => show(Number(slider.value)));
select.addEventListener('change', () => show(moves[Number(select.value)].t0));
document.querySelectorAll('[data-view]').forEach(b => b.addEventListener('click',
  () => Plotly.relayout('view', {'scene.camera': VIEWS[b.dataset.view]})));
Plotly.newPlot('view', traces, layout, {displaylogo: false, responsive: true}).then(() => {
  show(0);
  const canvas = document.querySelector('#view canvas');
  const gl = canvas && (canvas.getContext('webgl') || canvas.getContext('experimental-webgl') || canvas.getContext('webgl2'));
  if (!status.textContent.startsWith('error')) status.textContent = gl ? 'ready: webgl' : 'error: no webgl canvas';
  if (location.hash.includes('play')) document.getElementById('play').click();
});
"""

_STYLE = ("body{font-family:sans-serif;margin:0}#bar{padding:6px;display:flex;gap:10px;align-items:center;flex-wrap:wrap;"
          "background:#f1f3f5}#view{width:100vw;height:calc(100vh - 80px)}#panel{padding:4px 8px;font-family:monospace}"
          "#status{color:#888;font-size:11px}")


def cycle_page(scene: CycleScene) -> str:
    """The page's HTML: plotly.js from the installed package, the scene as JSON, our script."""
    from plotly.offline import get_plotlyjs

    title = f"{scene.data['cell']}: the cycle"
    return "\n".join([
        "<!DOCTYPE html>", "<html><head><meta charset='utf-8'>", f"<title>{_escape(title)}</title>",
        f"<style>{_STYLE}</style>", f"<script>{get_plotlyjs()}</script>", "</head><body>",
        "<div id='bar'><button id='play'>play</button>"
        "<label>speed <select id='speed'><option value='1'>1x (real time)</option><option value='2'>2x</option>"
        "<option value='5'>5x</option><option value='10'>10x</option></select></label>"
        "<input id='time' type='range' min='0' step='0.01' value='0' style='width:30vw'>"
        "<label>move <select id='move'></select></label>"
        "<span>view <button data-view='top'>top</button><button data-view='front'>front</button>"
        "<button data-view='iso'>iso</button></span><span id='methods'></span><span id='status'>loading</span></div>",
        "<div id='panel'></div><div id='view'></div>",
        "<script id='scene' type='application/json'>" + scene_json(scene).replace("</", "<\\/") + "</script>",
        f"<script>{_SCRIPT}</script>", "</body></html>", ""])


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
