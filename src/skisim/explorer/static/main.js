"use strict";
// The explorer's start: menus from /api/options, the tabs (roles, arrow keys), the wiring of
// every control, and the state restored from the URL.
import { request, state, $, $$, showErrors, postJSON, fillSelect, responseBody, setDesign,
  saveState, loadState } from "./core.js";
import { pressureChanged, setMode, wireField, download } from "./pressure.js";
import { solveSki, solveCarve, solveCompare } from "./design.js";
import { runTurn, cancelTurn } from "./turn.js";
import { showCourseFields } from "./course.js";

const onShow = { ski: solveSki, carve: solveCarve };
const shown = new Set(["pressure"]);

function showView(tab, focus = false) {
  for (const t of $$(".tab")) {
    const on = t === tab;
    t.classList.toggle("active", on); t.setAttribute("aria-selected", String(on));
    t.tabIndex = on ? 0 : -1;
  }
  $$(".view").forEach(v => v.classList.toggle("active", v.id === "view-" + tab.dataset.view));
  if (focus) tab.focus();
  const view = tab.dataset.view;
  state.view = view; saveState();
  if (onShow[view] && (view === "carve" || !shown.has(view))) onShow[view]();
  if (view === "pressure" && state.drawnDesignVersion !== state.designVersion) {
    pressureChanged();                               // the design changed in another view
  }
  shown.add(view);
  window.dispatchEvent(new Event("resize"));         // figures drawn while hidden: fit them
}
function wireTabs() {
  const tabs = $$(".tab");
  tabs.forEach((tab, i) => {
    tab.addEventListener("click", () => showView(tab));
    tab.addEventListener("keydown", (event) => {
      const next = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: tabs.length - 1 }[event.key];
      if (next === undefined) return;
      event.preventDefault();
      showView(tabs[(next + tabs.length) % tabs.length], true);
    });
  });
}
function presetDesign(name) {
  setDesign({ ski_preset: name, config_toml: "", fields: {} }, `ski preset ${name}`);
  $("#s-ski").value = name; $("#p-ski").value = name;
  state.skiUploadText = ""; $("#s-edit").value = "";
  for (const input of $$("#ski-form .field input")) input.value = "1";
}
function useFile(name, text) {
  state.uploadText = text; state.uploadName = name;
  for (const input of $$("#pressure-form .field input[type=text]")) input.value = "";
  // the file's moment: Mx when it sets one, else the edge angle
  const mode = /^\s*Mx\s*=/m.test(text) ? "Mx" : "edge_angle";
  $(`input[name=mode][value="${mode}"]`).checked = true; setMode();
  $("#p-ski").disabled = $("#p-snow").disabled = true;
  $("#p-upload-name").textContent = `using ${name}: its ski, snow and load replace the menus; ` +
    "what you type below applies on top";
  if (/^\s*\[ski[\].]/m.test(text)) {
    state.design = null; $("#design-in-use").textContent = `design: the [ski] of ${name}`;
  }
}
function clearFile() {
  state.uploadText = ""; state.uploadName = ""; $("#p-upload").value = "";
  $("#p-ski").disabled = $("#p-snow").disabled = false;
  $("#p-upload-name").textContent = "no file: presets above";
  const defaults = state.options.pressure_form.fields;
  for (const field of $$("#pressure-form .field")) {
    $("input[type=text]", field).value = defaults[field.dataset.key];
  }
  if (!state.design) presetDesign($("#p-ski").value);
}
function restore(saved) {
  if (!saved) return;
  if (saved.snow) $("#p-snow").value = saved.snow;
  if (saved.mode) $(`input[name=mode][value="${saved.mode}"]`).checked = true;
  for (const [key, value] of Object.entries(saved.fields || {})) {
    const input = $(`.field[data-key="${key}"] input[type=text]`);
    if (input) input.value = value;
  }
  if (saved.upload && saved.upload[1]) {
    const fields = saved.fields; useFile(saved.upload[0], saved.upload[1]);
    for (const [key, value] of Object.entries(fields || {})) {
      const input = $(`.field[data-key="${key}"] input[type=text]`);
      if (input) input.value = value;
    }
    if (saved.mode) $(`input[name=mode][value="${saved.mode}"]`).checked = true;
  }
  if (saved.design) {
    setDesign(saved.design, saved.designLabel || "the saved design");
    $("#s-ski").value = saved.design.ski_preset; $("#p-ski").value = saved.design.ski_preset;
    state.skiUploadText = saved.design.config_toml || "";
    $("#s-edit").value = state.skiUploadText;
    for (const [key, value] of Object.entries(saved.design.fields || {})) {
      const input = $(`#ski-form .field[data-key="${key}"] input`);
      if (input) input.value = value;
    }
  }
}

export async function start() {
  let response;
  try { response = await request("/api/options"); }
  catch (err) { $("#p-status").textContent = `the server is not reachable: ${err.message}`; return; }
  state.options = await responseBody(response);
  const o = state.options;
  if (!response.ok) { $("#p-status").textContent = Object.values(o.errors).join("; "); return; }
  fillSelect($("#p-ski"), o.ski_presets, o.pressure_form.ski_preset);
  fillSelect($("#p-snow"), o.snow_presets, o.pressure_form.snow_preset);
  fillSelect($("#t-model"), o.turn_models, o.turn_models[0]);
  fillSelect($("#course-snow"), [""].concat(o.snow_presets), "");
  $("#course-snow").options[0].textContent = "(the course's: race)";
  fillSelect($("#course-racer"), [""].concat(o.racer_presets), o.racer_preset);
  $("#course-racer").options[0].textContent = "(the controller's defaults)";
  fillSelect($("#t-ski\\.preset"), ["", "__design__"].concat(o.ski_presets), "");
  $("#t-ski\\.preset").options[0].textContent = "(the example's ski)";
  $("#t-ski\\.preset").options[1].textContent = "the design in use";
  fillSelect($("#s-ski"), o.ski_presets, o.pressure_form.ski_preset);
  $$(".k-preset").forEach((select, i) => {
    fillSelect(select, ["__design__"].concat(o.ski_presets),
      i === 0 ? "__design__" : o.ski_presets[Math.min(1, o.ski_presets.length - 1)]);
    select.options[0].textContent = "the design in use";
  });
  const lim = o.turn_limits;
  $("#t-limits").textContent = `At most ${lim.max_running} runs at once, ${lim.max_queued} ` +
    `waiting, ${lim.max_simulated_s} s simulated each (a course: ${o.caps.course.max_gates} ` +
    `gates, ${o.caps.course.max_simulated_s} s); closing the tab cancels its run.`;
  wireTabs();
  $("#s-ski").addEventListener("change", () => {
    state.skiUploadText = ""; $("#s-edit").value = ""; solveSki();
  });
  for (const input of $$("#ski-form input[type=text]")) {
    input.addEventListener("change", solveSki);
  }
  $("#s-upload").addEventListener("change", async (event) => {
    const file = event.target.files[0];
    state.skiUploadText = file ? await file.text() : ""; solveSki();
  });
  $("#s-edit-load").addEventListener("click", async () => {
    const [ok, body] = await postJSON("/api/ski/text", { ski_preset: $("#s-ski").value });
    if (ok) { $("#s-edit").value = body.toml; showErrors($("#ski-form"), {}); }
    else showErrors($("#ski-form"), body.errors);
  });
  $("#s-edit-apply").addEventListener("click", () => {
    state.skiUploadText = $("#s-edit").value; solveSki();
  });
  $("#s-edit-clear").addEventListener("click", () => {
    state.skiUploadText = ""; $("#s-upload").value = ""; solveSki();
  });
  $("#c-run").addEventListener("click", solveCarve);
  $("#k-run").addEventListener("click", solveCompare);
  for (const field of $$("#pressure-form .field")) wireField(field, pressureChanged);
  for (const input of $$("input[name=mode]")) {
    input.addEventListener("change", () => { setMode(); pressureChanged(); });
  }
  $("#p-ski").addEventListener("change", () => { presetDesign($("#p-ski").value); pressureChanged(); });
  $("#p-snow").addEventListener("change", () => {
    $("#f-snow\\.k").value = "";                     // the preset's k, unless typed again
    pressureChanged();
  });
  $("#p-upload").addEventListener("change", async (event) => {
    const file = event.target.files[0]; if (!file) return;
    useFile(file.name, await file.text()); pressureChanged();
  });
  $("#p-upload-clear").addEventListener("click", () => { clearFile(); pressureChanged(); });
  for (const button of $$("[data-download]")) {
    button.addEventListener("click", () => download(button.dataset.download));
  }
  $("#t-model").addEventListener("change", () =>
    showCourseFields($("#t-model").value === "course"));
  $("#t-run").addEventListener("click", runTurn);
  $("#t-cancel").addEventListener("click", cancelTurn);
  window.addEventListener("pagehide", () => {
    if (state.turnId) {
      request(`/api/turn/${state.turnId}/cancel`, { method: "POST", keepalive: true })
        .catch(() => {});
    }
  });
  const saved = loadState();
  restore(saved);
  state.started = true;
  setMode(); pressureChanged();
  const tab = saved && saved.view && $(`#tab-${saved.view}`);
  if (tab && saved.view !== "pressure") showView(tab);
}
document.addEventListener("DOMContentLoaded", start);
