// The transfer-function editor: opacity curve over the histogram, colour bar below.
// Click adds a point, drag moves it, right-click removes it; Ctrl+drag is window/level of
// the whole TF (tf_edit.hpp, windowDragged: right widens the window, up raises the level).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/view/panels.hpp"
#include "app/view/tf_edit.hpp"

namespace volray::view {

namespace {

ImU32 colorU32(const glm::dvec3& c, float alpha = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(float(c.r), float(c.g), float(c.b), alpha));
}

constexpr float kPointRadius = 5.0f;
constexpr float kColorBarHeight = 18.0f;

// The curve's rectangle on the screen and the data range across it: value along x,
// opacity 0 .. 1 up y.
struct CurveArea {
  ImVec2 origin, end, size;
  double lo, hi;
  float screenX(double x) const { return origin.x + float((x - lo) / (hi - lo)) * size.x; }
  float screenY(double a) const { return end.y - float(a) * size.y; }
  double valueAt(float px) const { return lo + double(px - origin.x) / size.x * (hi - lo); }
  double opacityAt(float py) const { return std::clamp(double(end.y - py) / size.y, 0.0, 1.0); }
  double unitsPerPixel() const { return (hi - lo) / size.x; }
};

// The histogram behind the curve, over the volume's value range.
void drawHistogram(ImDrawList* draw, const CurveArea& area, const Histogram& histogram,
                   bool logScale) {
  if (histogram.counts.empty() || !(histogram.hi > histogram.lo)) return;
  double peak = 0;
  for (auto c : histogram.counts)
    peak = std::max(peak, logScale ? std::log1p(double(c)) : double(c));
  double binWidth = (histogram.hi - histogram.lo) / histogram.counts.size();
  for (std::size_t b = 0; b < histogram.counts.size() && peak > 0; ++b) {
    double c = double(histogram.counts[b]);
    double height = (logScale ? std::log1p(c) : c) / peak;
    float x0 = area.screenX(histogram.lo + b * binWidth);
    float x1 = area.screenX(histogram.lo + (b + 1) * binWidth);
    draw->AddRectFilled(ImVec2(x0, area.screenY(height)), ImVec2(std::max(x1, x0 + 1), area.end.y),
                        IM_COL32(90, 90, 100, 255));
  }
}

// The opacity curve, coloured by the TF, filled below with its colour; the value axis.
void drawOpacityCurve(ImDrawList* draw, const CurveArea& area, const TransferFunction& tf) {
  const int segments = std::max(int(area.size.x / 2), 2);
  for (int s = 0; s < segments; ++s) {
    double x0 = area.lo + (area.hi - area.lo) * s / segments;
    double x1 = area.lo + (area.hi - area.lo) * (s + 1) / segments;
    ImVec2 p0(area.screenX(x0), area.screenY(tf.opacityAt(x0)));
    ImVec2 p1(area.screenX(x1), area.screenY(tf.opacityAt(x1)));
    glm::dvec3 color = tf.colorAt(0.5 * (x0 + x1));
    draw->AddQuadFilled(p0, p1, ImVec2(p1.x, area.end.y), ImVec2(p0.x, area.end.y),
                        colorU32(color, 0.35f));
    draw->AddLine(p0, p1, colorU32(color), 2.0f);
  }
  for (int t = 0; t <= 4; ++t) {
    double x = area.lo + (area.hi - area.lo) * t / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%.0f", std::abs(x) < 0.5 ? 0.0 : x);
    float width = ImGui::CalcTextSize(label).x;
    float px =
        std::clamp(area.screenX(x) - 0.5f * width, area.origin.x + 2, area.end.x - width - 2);
    draw->AddText(ImVec2(px, area.origin.y + 2), IM_COL32(170, 170, 180, 255), label);
  }
}

// The histogram's count of voxels in the bin holding `value` (0 outside it).
std::uint64_t voxelsAt(const Histogram& histogram, double value) {
  if (histogram.counts.empty() || !(histogram.hi > histogram.lo) || value < histogram.lo ||
      value > histogram.hi)
    return 0;
  auto b =
      std::size_t((value - histogram.lo) / (histogram.hi - histogram.lo) * histogram.counts.size());
  return histogram.counts[std::min(b, histogram.counts.size() - 1)];
}

}  // namespace

void TfEditorPanel::removeSelected(ViewerModel& model) {
  if (selectedOpacity_ < 0 && selectedColor_ < 0) return;
  model.history.begin(model.state);
  if (selectedOpacity_ >= 0 && removeOpacityPoint(model.state.tf, selectedOpacity_))
    selectedOpacity_ = -1;
  if (selectedColor_ >= 0 && removeColorPoint(model.state.tf, selectedColor_)) selectedColor_ = -1;
  model.history.end(model.state);
}

void TfEditorPanel::draw(ViewerModel& model) {
  // The axis spans the volume's values and every control point.
  axisLo_ = std::min(model.valueMin(), model.state.tf.lowest());
  axisHi_ = std::max(model.valueMax(), model.state.tf.highest());
  if (!(axisHi_ > axisLo_)) axisHi_ = axisLo_ + 1;

  ImGui::Checkbox("log histogram", &logScale_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160);
  EditState frameStart = model.state;
  bool changed = ImGui::SliderFloat("opacity factor", &opacityFactor_, 0.0f, 4.0f, "%.2f",
                                    ImGuiSliderFlags_Logarithmic);
  if (ImGui::IsItemActivated()) factorBase_ = model.state.tf;
  if (changed) model.state.tf = scaledOpacity(factorBase_, opacityFactor_);
  trackEdit(model, frameStart, changed);
  if (ImGui::IsItemDeactivated()) opacityFactor_ = 1.0f;  // applied; the slider restarts at 1
  ImGui::SameLine();
  Window w = windowOf(model.state.tf);
  ImGui::Text("   window %.0f  level %.0f %s", w.width, w.level, unit_.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("  (how?)");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "opacity curve: click adds a point, drag moves it, right-click or Delete "
        "removes it\ncolour bar: the same for colour points; a selected one gets "
        "a colour picker\nCtrl+drag (here or in the view): window/level of the "
        "whole TF, right widens the window, up raises the level\nCtrl+Z / Ctrl+Shift+Z: undo / "
        "redo");
  drawCurve(model);
  drawColorBar(model);
}

void TfEditorPanel::drawCurve(ViewerModel& model) {
  TransferFunction& tf = model.state.tf;
  ImVec2 origin = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.y = std::max(size.y - kColorBarHeight - ImGui::GetStyle().ItemSpacing.y, 40.0f);
  size.x = std::max(size.x, 100.0f);
  ImGui::InvisibleButton("tf_curve", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  bool hovered = ImGui::IsItemHovered();
  const CurveArea area{origin, ImVec2(origin.x + size.x, origin.y + size.y), size, axisLo_,
                       axisHi_};
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(area.origin, area.end, IM_COL32(30, 30, 34, 255));
  drawHistogram(draw, area, histogram_, logScale_);
  drawOpacityCurve(draw, area, tf);
  ImVec2 mouse = ImGui::GetIO().MousePos;
  double mouseX = area.valueAt(mouse.x), mouseA = area.opacityAt(mouse.y);
  int hover =
      hovered ? pickOpacityPoint(tf, mouseX, mouseA, area.unitsPerPixel(), 1.0 / size.y, 8.0) : -1;
  for (int i = 0; i < int(tf.opacity.size()); ++i) {
    ImVec2 p(area.screenX(tf.opacity[i].x), area.screenY(tf.opacity[i].a));
    bool strong = i == hover || i == selectedOpacity_ || i == dragOpacity_;
    draw->AddCircleFilled(p, strong ? kPointRadius + 2 : kPointRadius,
                          i == selectedOpacity_ ? IM_COL32(255, 200, 60, 255) : IM_COL32_WHITE);
    draw->AddCircle(p, kPointRadius + 2, IM_COL32_BLACK);
  }
  editCurve(model, hovered, hover, mouseX, mouseA, area.unitsPerPixel());
  if (hovered)  // the value under the mouse, in data units, with the histogram count there
    ImGui::SetTooltip("value %.1f %s   opacity %.3f   voxels %llu", mouseX, unit_.c_str(),
                      tf.opacityAt(mouseX),
                      static_cast<unsigned long long>(voxelsAt(histogram_, mouseX)));
}

// The mouse on the curve: a click adds or picks a point and a drag moves it; Ctrl+drag is
// window/level (tf_edit.hpp, windowDragged); a right-click removes the point under it.
void TfEditorPanel::editCurve(ViewerModel& model, bool hovered, int hover, double mouseX,
                              double mouseA, double unitsPerPixel) {
  TransferFunction& tf = model.state.tf;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    model.history.begin(model.state);
    if (ImGui::GetIO().KeyCtrl) {
      windowDrag_ = true;
      windowBase_ = tf;
    } else {
      int i = hover >= 0 ? hover : addOpacityPoint(tf, mouseX, mouseA);
      dragOpacity_ = selectedOpacity_ = i;
      selectedColor_ = -1;
    }
  }
  if (dragOpacity_ >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left))
    moveOpacityPoint(tf, dragOpacity_, std::clamp(mouseX, axisLo_, axisHi_), mouseA);
  if (windowDrag_ && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    ImVec2 drag = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.0f);
    Window from = windowOf(windowBase_);
    Window to = windowDragged(from, drag.x, drag.y, unitsPerPixel);
    tf = windowLevel(windowBase_, from, to);
  }
  if ((dragOpacity_ >= 0 || windowDrag_) && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    dragOpacity_ = -1;
    windowDrag_ = false;
    model.history.end(model.state);
  }
  if (hovered && hover >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    model.history.begin(model.state);
    removeOpacityPoint(tf, hover);
    model.history.end(model.state);
    selectedOpacity_ = -1;
  }
}

void TfEditorPanel::drawColorBar(ViewerModel& model) {
  TransferFunction& tf = model.state.tf;
  ImVec2 origin = ImGui::GetCursorScreenPos();
  float width = std::max(ImGui::GetContentRegionAvail().x, 100.0f);
  ImGui::InvisibleButton("tf_colors", ImVec2(width, kColorBarHeight),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  auto toScreenX = [&](double x) {
    return origin.x + float((x - axisLo_) / (axisHi_ - axisLo_)) * width;
  };
  const int segments = std::max(int(width / 2), 2);
  for (int s = 0; s < segments; ++s) {
    double x0 = axisLo_ + (axisHi_ - axisLo_) * s / segments;
    double x1 = axisLo_ + (axisHi_ - axisLo_) * (s + 1) / segments;
    draw->AddRectFilled(ImVec2(toScreenX(x0), origin.y),
                        ImVec2(toScreenX(x1) + 1, origin.y + kColorBarHeight),
                        colorU32(tf.colorAt(0.5 * (x0 + x1))));
  }
  double unitsPerPixel = (axisHi_ - axisLo_) / width;
  double mouseX = axisLo_ + double(ImGui::GetIO().MousePos.x - origin.x) * unitsPerPixel;
  int hover = hovered ? pickColorPoint(tf, mouseX, unitsPerPixel, 6.0) : -1;
  for (int i = 0; i < int(tf.color.size()); ++i) {
    float x = toScreenX(tf.color[i].x);
    ImVec2 a(x, origin.y + 4), b(x - 6, origin.y + kColorBarHeight),
        c(x + 6, origin.y + kColorBarHeight);
    draw->AddTriangleFilled(a, b, c, colorU32(tf.color[i].rgb));
    draw->AddTriangle(
        a, b, c, i == selectedColor_ || i == hover ? IM_COL32(255, 200, 60, 255) : IM_COL32_WHITE,
        2.0f);
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    model.history.begin(model.state);
    int i = hover >= 0
                ? hover
                : addColorPoint(tf, std::clamp(mouseX, axisLo_, axisHi_), tf.colorAt(mouseX));
    dragColor_ = selectedColor_ = i;
    selectedOpacity_ = -1;
  }
  if (dragColor_ >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left))
    moveColorPoint(tf, dragColor_, std::clamp(mouseX, axisLo_, axisHi_));
  if (dragColor_ >= 0 && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    dragColor_ = -1;
    model.history.end(model.state);
  }
  if (hovered && hover >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    model.history.begin(model.state);
    removeColorPoint(tf, hover);
    model.history.end(model.state);
    selectedColor_ = -1;
  }
  if (selectedColor_ >= 0 && selectedColor_ < int(tf.color.size())) {
    glm::vec3 rgb(tf.color[selectedColor_].rgb);
    ImGui::SetNextItemWidth(260);
    EditState frameStart = model.state;
    bool changed = ImGui::ColorEdit3("point colour", &rgb.x);
    if (changed) tf.color[selectedColor_].rgb = glm::dvec3(rgb);
    trackEdit(model, frameStart, changed);
    ImGui::SameLine();
    ImGui::Text("at %.1f", tf.color[selectedColor_].x);
  }
}

}  // namespace volray::view
