// The volumes panel (CONTRACT §12): the scene's volumes after the first, each shown or not
// and its opacity factor; for a label map its labels' table (colour, opacity, visibility,
// a name filter, show/hide all) and the label last picked in the view. Rows sit at a fixed
// pitch (kVolumesRow) so that the viewer's X11 test finds them.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "app/view/panels.hpp"
#include "core/labels.hpp"

namespace volray::view {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Moves the cursor to row r of the panel (window coordinates: the title bar included).
void row(int r) {
  ImGui::SetCursorPos(ImVec2(8, kVolumesTop + kVolumesRow * float(r)));
}

}  // namespace

int VolumesPanel::drawVolumes(ViewerModel& model, int r) {
  auto& layers = model.state.layers;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    ImGui::PushID(int(k));
    LayerState& l = layers[k];
    row(r++);
    edited(model, [&] { return ImGui::Checkbox("##shown", &l.visible); });
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    edited(model, [&] {
      float opacity = float(l.opacity);
      bool changed = ImGui::SliderFloat("##opacity", &opacity, 0.0f, 1.0f, "opacity %.2f");
      if (changed) l.opacity = opacity;
      return changed;
    });
    ImGui::SameLine();
    // A segmentation's layers (one file, a label map each) are told apart by their layer.
    std::string name = std::filesystem::path(l.layer.source).filename().string();
    if (const Volume* v = l.layer.volume.get(); v && v->components > 1)
      name += (isSegmentation(l.layer.source) ? " layer " : " component ") +
              std::to_string(v->componentShown);
    ImGui::Text("%s", name.c_str());
    if (l.layer.isLabels) {
      ImGui::SameLine();
      if (ImGui::RadioButton("labels", selected_ == int(k))) selected_ = int(k);
    }
    ImGui::PopID();
  }
  return r;
}

void VolumesPanel::drawLabels(ViewerModel& model, std::vector<LabelEntry>& entries, int r) {
  row(r++);
  ImGui::SetNextItemWidth(150);
  ImGui::InputTextWithHint("##filter", "search labels by name", &filter_);
  std::string wanted = lower(filter_);
  auto matches = [&](const LabelEntry& e) {
    return wanted.empty() || lower(e.name).find(wanted) != std::string::npos;
  };
  for (bool show : {true, false}) {
    ImGui::SameLine();
    edited(model, [&] {
      bool pressed = ImGui::Button(show ? "show all" : "hide all");
      if (pressed)
        for (LabelEntry& e : entries)
          if (matches(e) && e.value != 0) e.visible = show;
      return pressed;
    });
  }
  // The table's rows, in a child that scrolls; row i at a fixed pitch inside it.
  row(r);
  ImGui::BeginChild("labels", ImVec2(0, 0));
  int shown = 0;
  for (LabelEntry& e : entries) {
    if (!matches(e)) continue;
    ImGui::SetCursorPos(ImVec2(0, kVolumesRow * float(shown++)));
    ImGui::PushID(e.value);
    edited(model, [&] { return ImGui::Checkbox("##visible", &e.visible); });
    ImGui::SameLine();
    edited(model, [&] {
      float color[3] = {float(e.color.r), float(e.color.g), float(e.color.b)};
      bool changed = ImGui::ColorEdit3("##color", color, ImGuiColorEditFlags_NoInputs);
      if (changed) e.color = glm::dvec3(color[0], color[1], color[2]);
      return changed;
    });
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    edited(model, [&] {
      float opacity = float(e.opacity);
      bool changed = ImGui::SliderFloat("##a", &opacity, 0.0f, 1.0f, "%.2f");
      if (changed) e.opacity = opacity;
      return changed;
    });
    ImGui::SameLine();
    ImGui::Text("%d %s", e.value, e.name.c_str());
    ImGui::PopID();
  }
  ImGui::EndChild();
}

void VolumesPanel::draw(ViewerModel& model, const std::string& picked) {
  auto& layers = model.state.layers;
  int r = drawVolumes(model, 0);
  if (selected_ >= int(layers.size()) || selected_ < 0 ||
      !layers[std::size_t(selected_)].layer.isLabels) {
    selected_ = -1;
    for (std::size_t k = 0; k < layers.size() && selected_ < 0; ++k)
      if (layers[k].layer.isLabels) selected_ = int(k);
  }
  row(r++);
  ImGui::TextDisabled("picked: %s", picked.empty() ? "(click the view)" : picked.c_str());
  if (selected_ >= 0) drawLabels(model, layers[std::size_t(selected_)].layer.labels.entries, r);
}

}  // namespace volray::view
