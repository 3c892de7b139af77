// The settings panel: files, presets, the render settings of the scene file (each widget
// edits the RenderSettings field the scene's "render" object holds), quality and status.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/view/panels.hpp"
#include "core/settings.hpp"

namespace volray::view {

void trackEdit(ViewerModel& model, const EditState& before, bool changed) {
  if (changed && !model.history.editing()) model.history.begin(before);
  if (ImGui::IsItemDeactivated() || (changed && !ImGui::IsItemActive()))
    model.history.end(model.state);
}

const std::vector<std::pair<const char*, const char*>>& keyBindings() {
  static const std::vector<std::pair<const char*, const char*>> bindings = {
      {"left-drag", "rotate (trackball)"},
      {"middle-drag, Shift+left-drag", "pan"},
      {"right-drag, wheel", "zoom"},
      {"Ctrl+left-drag", "window/level of the TF (right: wider window, up: higher level)"},
      {"r", "reset the camera"},
      {"1 2 3 4 5 6", "anterior, posterior, left, right, superior, inferior view"},
      {"Ctrl+Z, Ctrl+Shift+Z (Ctrl+Y)", "undo, redo (TF and settings)"},
      {"Ctrl+S", "save the scene"},
      {"F12", "screenshot (PNG, the view's size)"},
      {"Delete", "remove the selected TF point"},
      {"h, ?", "this help"},
      {"Ctrl+Q, Esc", "quit (Esc closes this help first)"},
      {"TF: click / drag / right-click", "add / move / remove a point"},
      {"drop a file on the window", "open a volume, scene or TF file"},
      {"l", "next layout: 3D, four-up, conventional, axial, coronal, sagittal"},
      {"double-click a view", "maximise it, and back"},
      {"slice: wheel, Up/Down, PgUp/PgDn", "move the slice a voxel step (Shift: ten)"},
      {"slice: click, left-drag", "move the crosshair (the other slices follow)"},
      {"slice: right-drag", "window/level of the slices (right: wider, up: higher)"},
      {"slice: middle-drag, Ctrl+wheel", "pan, zoom"},
  };
  return bindings;
}

namespace {

// A combo over an enum's name table (core/settings.hpp): the names the scene file uses.
template <class E>
bool enumCombo(const char* label, E& value) {
  bool changed = false;
  if (ImGui::BeginCombo(label, toString(value))) {
    for (const auto& entry : enumNames(E{})) {
      if (ImGui::Selectable(entry.name, entry.value == value) && entry.value != value) {
        value = entry.value;
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool sliderDouble(const char* label, double& value, double lo, double hi, const char* format,
                  bool logarithmic = false) {
  float f = float(value);
  bool changed = ImGui::SliderFloat(label, &f, float(lo), float(hi), format,
                                    logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
  if (changed) value = f;
  return changed;
}

// The crop box (world mm, per axis) and one clip plane, as the scene's render.crop and
// render.clip_plane hold them.
void drawCropping(ViewerModel& model) {
  RenderSettings& r = model.state.render;
  const Box box = model.volume().bounds();
  bool cropOn = r.crop.has_value();
  edited(model, [&] {
    bool c = ImGui::Checkbox("crop box", &cropOn);
    if (c) r.crop = cropOn ? std::optional<CropBox>(CropBox{box.lo, box.hi}) : std::nullopt;
    return c;
  });
  if (r.crop) {
    const char* axes[3] = {"x: R..L (mm)", "y: A..P (mm)", "z: I..S (mm)"};
    for (int a = 0; a < 3; ++a) {
      float lo = float(r.crop->lo[a]), hi = float(r.crop->hi[a]);
      float speed = float((box.hi[a] - box.lo[a]) / 400.0);
      edited(model, [&] {
        bool c =
            ImGui::DragFloatRange2(axes[a], &lo, &hi, speed, float(box.lo[a]), float(box.hi[a]),
                                   "%.1f", "%.1f", ImGuiSliderFlags_AlwaysClamp);
        if (c && lo < hi) r.crop->lo[a] = lo, r.crop->hi[a] = hi;
        return c;
      });
    }
  }
  bool clipOn = r.clipPlane.has_value();
  edited(model, [&] {
    bool c = ImGui::Checkbox("clip plane", &clipOn);
    // A new plane through the centre, facing the camera: the near half is cut away.
    if (c)
      r.clipPlane = clipOn
                        ? std::optional<ClipPlane>(ClipPlane{box.centre(), model.camera.forward()})
                        : std::nullopt;
    return c;
  });
  if (r.clipPlane) {
    ClipPlane& p = *r.clipPlane;
    double offset = glm::dot(p.origin - box.centre(), p.normal);
    double reach = 0.5 * glm::length(box.size());
    edited(model, [&] {
      bool c = sliderDouble("offset (mm)", offset, -reach, reach, "%.1f");
      if (c) p.origin = box.centre() + offset * p.normal;
      return c;
    });
    edited(model, [&] {
      bool c = ImGui::Button("face the camera");
      if (c) p.normal = model.camera.forward(), p.origin = box.centre() + offset * p.normal;
      return c;
    });
    ImGui::SameLine();
    edited(model, [&] {
      bool c = ImGui::Button("flip");
      if (c) p.normal = -p.normal;
      return c;
    });
    ImGui::TextDisabled("normal %.2f %.2f %.2f (kept side)", p.normal.x, p.normal.y, p.normal.z);
  }
}

// The layout and the slice views (CONTRACT §15), as the scene's "slices" holds them.
void drawViews(ViewerModel& model) {
  SliceViews& s = model.slices;
  enumCombo("layout (l)", s.layout);
  if (s.layout == ViewLayout::threeD) return;
  enumCombo("convention", s.convention);
  enumCombo("planes", s.align);
  ImGui::Checkbox("TF colours in the slices", &s.tfColors);
  ImGui::Checkbox("the planes in the 3D view", &s.planesIn3d);
  ImGui::TextUnformatted("window:");
  ImGui::SameLine();
  if (ImGui::SmallButton("auto")) s.windowLevel.reset();
  for (const std::string& name : windowPresetNames()) {
    ImGui::SameLine();
    if (ImGui::SmallButton(name.c_str())) s.windowLevel = windowPreset(name);
  }
  if (s.windowLevel)
    ImGui::TextDisabled("W %.5g  L %.5g (right-drag in a slice)", s.windowLevel->window,
                        s.windowLevel->level);
  const glm::dvec3& c = model.sliceState.crosshair;
  ImGui::TextDisabled("crosshair (%.1f, %.1f, %.1f) mm LPS", c.x, c.y, c.z);
}

// The optical model and single scattering's albedo, phase function, light and shadows, as
// the scene's render.model and render.scattering hold them (CONTRACT §10).
void drawLighting(ViewerModel& model) {
  RenderSettings& r = model.state.render;
  Scattering& sc = r.scattering;
  edited(model, [&] { return enumCombo("model", r.model); });
  if (r.model != OpticalModel::singleScattering) return;
  edited(model, [&] { return sliderDouble("albedo", sc.albedo, 0, 1, "%.2f"); });
  edited(model, [&] { return enumCombo("phase", sc.phase.function); });
  PhaseFunction f = sc.phase.function;
  if (f == PhaseFunction::henyeyGreenstein || f == PhaseFunction::schlick ||
      f == PhaseFunction::mixture)
    edited(model, [&] { return sliderDouble("g (mean cosine)", sc.phase.g, -0.99, 0.99, "%.2f"); });
  if (f == PhaseFunction::mixture) {
    edited(model, [&] { return sliderDouble("g2", sc.phase.g2, -0.99, 0.99, "%.2f"); });
    edited(model, [&] { return sliderDouble("weight of g", sc.phase.weight, 0, 1, "%.2f"); });
  }
  if (sc.lights.empty()) sc.lights.emplace_back();  // the headlight, made editable
  Light& light = sc.lights.front();
  edited(model, [&] {
    bool c = ImGui::Button("light from the upper left");
    // Fixed in the scene: toward the camera, to its left and up, as the view is now.
    const Camera& cam = model.camera;
    if (c)
      light.direction = glm::normalize(-cam.forward() - cam.right() + cam.up()),
      light.position.reset();
    return c;
  });
  ImGui::SameLine();
  edited(model, [&] {
    bool c = ImGui::Button("headlight");
    if (c) light.direction.reset(), light.position.reset();
    return c;
  });
  edited(model,
         [&] { return sliderDouble("intensity", light.intensity, 0.1, 1000, "%.1f", true); });
  edited(model, [&] { return enumCombo("shadows", sc.shadows); });
  if (sc.shadows == ShadowMethod::ray)
    edited(model, [&] {
      return sliderDouble("shadow step (steps)", sc.shadowStep, 0.5, 8, "%.2f", true);
    });
  else
    edited(model, [&] {
      return sliderDouble("light volume scale", sc.lightVolumeScale, 0.125, 1, "%.3f", true);
    });
  if (r.shading.model != ShadingModel::none)
    edited(model, [&] { return sliderDouble("surface weight", sc.surfaceWeight, 0, 1, "%.2f"); });
}

// The render settings of the scene's "render" object: blend, accuracy, sampling, shading.
void drawRendering(ViewerModel& model) {
  RenderSettings& r = model.state.render;
  edited(model, [&] { return enumCombo("blend", r.blend); });
  if (r.blend == Blend::isosurface) {
    double iso = r.iso.value_or(0.5 * (model.valueMin() + model.valueMax()));
    edited(model, [&] {
      bool c = sliderDouble("iso value", iso, model.valueMin(), model.valueMax(), "%.1f");
      if (c || !r.iso) r.iso = iso;
      return c;
    });
  }
  bool bounded = r.maxError.has_value();
  edited(model, [&] {
    bool c = ImGui::Checkbox("max error", &bounded);
    if (c) r.maxError = bounded ? std::optional<double>(4.0 / 255) : std::nullopt;
    return c;
  });
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Choose the step and classification for this RMSE against the exact "
        "image (full-quality frames; the choice shows above)");
  if (r.maxError) {
    ImGui::SameLine();
    double units = *r.maxError * 255;
    edited(model, [&] {
      bool c = sliderDouble("/255##maxerror", units, 0.25, 32, "%.2f", true);
      if (c) r.maxError = units / 255;
      return c;
    });
  }
  edited(model, [&] { return enumCombo("classification", r.classification); });
  edited(model, [&] { return enumCombo("interpolation", r.interpolation); });
  double spacing = model.volume().smallestSpacing();
  double step = resolveStep(r.step, model.volume());
  edited(model, [&] {
    bool c = sliderDouble("step (mm)", step, 0.05 * spacing, 4.0 * spacing, "%.3f", true);
    if (c) r.step = StepLength(step);
    return c;
  });
  edited(model, [&] { return enumCombo("shading", r.shading.model); });
  if (r.shading.model != ShadingModel::none) {
    edited(model, [&] { return sliderDouble("ambient", r.shading.ambient, 0, 1, "%.2f"); });
    edited(model, [&] { return sliderDouble("diffuse", r.shading.diffuse, 0, 1, "%.2f"); });
    edited(model, [&] { return sliderDouble("specular", r.shading.specular, 0, 1, "%.2f"); });
    if (r.shading.model == ShadingModel::blinnPhong)
      edited(model,
             [&] { return sliderDouble("shininess", r.shading.shininess, 1, 128, "%.0f", true); });
    else
      edited(model,
             [&] { return sliderDouble("roughness", r.shading.roughness, 0.02, 1, "%.2f"); });
    edited(model, [&] { return enumCombo("gradient", r.gradient); });
  }
  glm::vec3 background(r.background);
  edited(model, [&] {
    bool c = ImGui::ColorEdit3("background", &background.x);
    if (c) r.background = glm::dvec3(background);
    return c;
  });
}

void drawQuality(ViewerModel& model) {
  float idle = float(model.quality.idleSeconds);
  if (ImGui::SliderFloat("idle delay (s)", &idle, 0.0f, 2.0f, "%.2f"))
    model.quality.idleSeconds = idle;
  ImGui::Checkbox("always full quality", &model.quality.alwaysFull);
  ImGui::Text("interaction: %.0f%% of the pixels, step x2",
              100 * model.quality.scale * model.quality.scale);
}

}  // namespace

void SettingsPanel::drawStatus(const FrameInfo& info) {
  ImGui::Text("%s frame: %.0f ms, %d x %d", info.fullQuality ? "full-quality" : "interaction",
              info.frameMs, info.width, info.height);
  if (info.maxError > 0)
    ImGui::TextColored(info.met ? ImVec4(0.6f, 1, 0.6f, 1) : ImVec4(1, 0.6f, 0.4f, 1),
                       "error %.2f/255 (target %.2f/255%s): %s, step %.3f mm", info.estimate * 255,
                       info.maxError * 255, info.met ? "" : ", NOT met",
                       info.classification.c_str(), info.step);
  if (!status_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text,
                          error_ ? ImVec4(1, 0.4f, 0.4f, 1) : ImVec4(0.6f, 1, 0.6f, 1));
    ImGui::TextWrapped("%s", status_.c_str());
    ImGui::PopStyleColor();
  }
}

void SettingsPanel::drawFiles(const ViewerModel& model, const ViewerActions& actions) {
  bool enter = ImGui::InputTextWithHint("##open", "a volume, scene or TF file; or drop one",
                                        &openPath_, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("open") || enter) actions.open(openPath_);
  if (actions.recent && !actions.recent->empty() && ImGui::BeginCombo("recent", "recent files")) {
    for (const std::string& path : *actions.recent)
      if (ImGui::Selectable(path.c_str())) actions.open(path);
    ImGui::EndCombo();
  }
  ImGui::InputText("##scene", &scenePath_);
  ImGui::SameLine();
  if (ImGui::Button("save scene")) actions.saveScene(scenePath_);
  ImGui::InputText("##tf", &tfPath_);
  ImGui::SameLine();
  if (ImGui::Button("load TF")) actions.loadTf(tfPath_);
  ImGui::SameLine();
  if (ImGui::Button("save TF")) actions.saveTf(tfPath_, tfFormat_);
  ImGui::SetNextItemWidth(120);
  enumCombo("format of save TF", tfFormat_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("volray JSON, ParaView JSON, or Slicer .vp (with the shading)");
  ImGui::InputText("##shot", &screenshotPath_);
  ImGui::SameLine();
  if (ImGui::Button("screenshot")) actions.screenshot(screenshotPath_, 0, 0);
  ImGui::SetNextItemWidth(120);
  ImGui::InputInt2("##shotsize", shotSize_);
  ImGui::SameLine();
  if (ImGui::Button("screenshot at size"))
    actions.screenshot(screenshotPath_, std::clamp(shotSize_[0], 1, 16384),
                       std::clamp(shotSize_[1], 1, 16384));
  ImGui::TextDisabled("undo %zu  redo %zu   (h: help)", model.history.undoCount(),
                      model.history.redoCount());
}

void SettingsPanel::drawPresets(ViewerModel& model, const ViewerActions& actions) {
  if (ImGui::BeginTable("presets", 4)) {
    for (const std::string& key : *actions.presets) {
      std::string name = std::filesystem::path(key).stem().string();
      ImGui::TableNextColumn();
      ImGui::PushID(key.c_str());
      std::uintptr_t texture = actions.presetThumbnail(key);
      bool clicked = texture ? ImGui::ImageButton(reinterpret_cast<ImTextureID>(texture),
                                                  ImVec2(56, 56), ImVec2(0, 1), ImVec2(1, 0))
                             : ImGui::Button("...", ImVec2(64, 64));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", key.c_str());
      ImGui::TextUnformatted(name.size() > 11 ? (name.substr(0, 10) + ".").c_str() : name.c_str());
      if (clicked) {
        EditState before = model.state;
        actions.applyPreset(key);
        model.history.begin(before);
        model.history.end(model.state);
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  ImGui::InputTextWithHint("##presetname", "name", &presetName_);
  ImGui::SameLine();
  if (ImGui::Button("save as preset")) actions.savePreset(presetName_);
}

void SettingsPanel::draw(ViewerModel& model, const FrameInfo& info, const ViewerActions& actions) {
  ImGui::PushItemWidth(-130);  // room for the labels on the right
  drawStatus(info);
  if (ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) drawFiles(model, actions);
  if (ImGui::CollapsingHeader("Presets", ImGuiTreeNodeFlags_DefaultOpen))
    drawPresets(model, actions);
  if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) drawViews(model);
  if (ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) drawRendering(model);
  if (ImGui::CollapsingHeader("Light")) drawLighting(model);
  if (ImGui::CollapsingHeader("Crop and clip")) drawCropping(model);
  if (ImGui::CollapsingHeader("Quality", ImGuiTreeNodeFlags_DefaultOpen)) drawQuality(model);
  ImGui::PopItemWidth();
}

}  // namespace volray::view
