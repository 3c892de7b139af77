#include "app/view/slice_panel.hpp"

#include "app/view/image_texture.hpp"

// glad before GLFW, and GLFW without its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace volray::view {

namespace {
// A window point as the grid's pixel coordinates (centres at integers).
glm::dvec2 pixelIn(const ViewRect& rect, ImVec2 p) {
  return glm::dvec2(p.x - rect.x - 0.5, p.y - rect.y - 0.5);
}
const char* nameOf(ViewKind kind) {
  return kind == ViewKind::axial ? "axial" : kind == ViewKind::coronal ? "coronal" : "sagittal";
}
ImU32 amber(float alpha = 1) {
  return ImGui::GetColorU32(ImVec4(1, 0.85f, 0.3f, alpha));
}
// Amber text on a dark backing: legible over bone and over the crosshair.
void backedText(ImDrawList* draw, ImVec2 at, const char* text) {
  ImVec2 size = ImGui::CalcTextSize(text);
  draw->AddRectFilled(ImVec2(at.x - 2, at.y), ImVec2(at.x + size.x + 2, at.y + size.y),
                      ImGui::GetColorU32(ImVec4(0, 0, 0, 0.55f)));
  draw->AddText(at, amber(), text);
}
}  // namespace

WindowLevel SlicePanel::windowLevel(const ViewerModel& model) {
  if (model.slices.windowLevel) return *model.slices.windowLevel;
  if (!defaultWindow_) defaultWindow_ = defaultWindowLevel(model.volume());
  return *defaultWindow_;
}

void SlicePanel::update(Drawn& d, const ViewerModel& model, const SliceGrid& grid,
                        const WindowLevel& wl, bool logFrames) {
  bool tfColors = model.slices.tfColors;
  bool same = d.valid && d.grid == grid && d.windowLevel == wl && d.tfColors == tfColors &&
              (!tfColors || d.tf == model.state.tf) && d.layers == model.state.layers;
  if (same) return;
  auto start = std::chrono::steady_clock::now();
  std::vector<float> values = reslice(model.volume(), grid);
  double resliceMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  Image image = sliceImage(values, grid, wl, tfColors ? &model.state.tf : nullptr);
  // The other volumes over it, as the volumes panel shows them (CONTRACT §15).
  std::vector<SliceOverlay> overlays;
  for (const LayerState& l : model.state.layers)
    if (l.visible) overlays.push_back({&l.layer, l.opacity});
  overlaySlice(image, grid, overlays);
  d.texture = rgba8Texture(image, false, true);
  d.grid = grid, d.windowLevel = wl, d.tfColors = tfColors, d.valid = true;
  d.layers = model.state.layers;
  if (tfColors) d.tf = model.state.tf;
  if (logFrames) {
    double totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("volray view: slice %s %d x %d at %.2f mm: reslice %.2f ms, shown after %.2f ms\n",
                toString(grid.plane), grid.width, grid.height, grid.position(), resliceMs, totalMs);
    std::fflush(stdout);
  }
}

void SlicePanel::draw(ViewerModel& model, const std::vector<ViewRect>& views, bool logFrames) {
  active_ = false;
  constexpr ImGuiWindowFlags flags =
      ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
      ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBringToFrontOnFocus;
  for (const ViewRect& rect : views) {
    if (rect.kind == ViewKind::threeD) continue;
    SliceGrid grid = model.sliceState.grid(model.volume(), model.slices, rect);
    Drawn& d = views_[int(grid.plane)];
    update(d, model, grid, windowLevel(model), logFrames);
    ImGui::SetNextWindowPos(ImVec2(float(rect.x), float(rect.y)));
    ImGui::SetNextWindowSize(ImVec2(float(rect.width), float(rect.height)));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0);
    ImGui::Begin(nameOf(rect.kind), nullptr, flags);
    ImGui::Image(reinterpret_cast<ImTextureID>(std::uintptr_t(d.texture.id())),
                 ImVec2(float(grid.width), float(grid.height)));
    bool hovered = ImGui::IsItemHovered();
    input(model, rect, grid, hovered);
    // The overlay follows this frame's input (the crosshair may have moved); the image
    // catches up next frame.
    overlay(model, rect, model.sliceState.grid(model.volume(), model.slices, rect), hovered);
    ImGui::End();
    ImGui::PopStyleVar(2);
  }
}

void SlicePanel::drawPlanesIn3d(const ViewerModel& model, const ViewRect& rect) {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  draw->PushClipRect(ImVec2(float(rect.x), float(rect.y)),
                     ImVec2(float(rect.x + rect.width), float(rect.y + rect.height)));
  auto screen = [&](const glm::dvec3& p) -> std::optional<ImVec2> {
    auto q = model.camera.project(p, rect.width, rect.height);
    if (!q) return std::nullopt;
    return ImVec2(float(rect.x + q->x), float(rect.y + q->y));
  };
  const ImVec4 colors[3] = {{0.95f, 0.35f, 0.35f, 0.9f},   // axial
                            {0.45f, 0.85f, 0.35f, 0.9f},   // coronal
                            {0.95f, 0.85f, 0.30f, 0.9f}};  // sagittal
  for (SlicePlane plane : {SlicePlane::axial, SlicePlane::coronal, SlicePlane::sagittal}) {
    SliceFrame f = sliceFrame(plane, model.slices.convention, model.slices.align, model.volume());
    SliceExtent e = sliceExtent(model.volume(), f);
    double n = glm::dot(model.sliceState.crosshair, f.normal);
    glm::dvec2 corners[4] = {
        {e.right.x, e.down.x}, {e.right.y, e.down.x}, {e.right.y, e.down.y}, {e.right.x, e.down.y}};
    for (int k = 0; k < 4; ++k) {
      const glm::dvec2 &a = corners[k], &b = corners[(k + 1) % 4];
      auto pa = screen(a.x * f.right + a.y * f.down + n * f.normal);
      auto pb = screen(b.x * f.right + b.y * f.down + n * f.normal);
      if (pa && pb) draw->AddLine(*pa, *pb, ImGui::GetColorU32(colors[int(plane)]), 1.5f);
    }
  }
  if (auto c = screen(model.sliceState.crosshair))
    draw->AddCircleFilled(*c, 3.5f, ImGui::GetColorU32(ImVec4(0.3f, 0.9f, 1.0f, 1.0f)));
  draw->PopClipRect();
}

void SlicePanel::input(ViewerModel& model, const ViewRect& rect, const SliceGrid& grid,
                       bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  SliceViewsModel& s = model.sliceState;
  if (hovered && !dragging_) {
    if (io.MouseWheel != 0) {
      // Ctrl+wheel zooms; the wheel moves the slice a voxel step a notch (Shift: ten).
      if (io.KeyCtrl)
        s.zoom(rect.kind, std::pow(1.15, io.MouseWheel));
      else
        s.scroll(model.volume(), model.slices, rect.kind, io.MouseWheel * (io.KeyShift ? 10 : 1));
      active_ = true;
    }
    double keySteps =
        ImGui::IsKeyPressed(GLFW_KEY_UP) || ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP)       ? 1
        : ImGui::IsKeyPressed(GLFW_KEY_DOWN) || ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN) ? -1
                                                                                        : 0;
    if (keySteps != 0)
      s.scroll(model.volume(), model.slices, rect.kind, keySteps * (io.KeyShift ? 10 : 1));
    for (int button = 0; button < 3; ++button)
      if (ImGui::IsMouseClicked(button)) {
        dragging_ = rect.kind, dragButton_ = button;
        dragFrom_ = windowLevel(model);
        dragX_ = io.MousePos.x, dragY_ = io.MousePos.y;
        // A press on the crop box's edge drags that face (one undoable edit).
        const auto& crop = model.state.render.crop;
        cropEdge_.reset();
        if (button == ImGuiMouseButton_Left && crop)
          cropEdge_ = cropEdgeNear(grid, *crop, pixelIn(rect, io.MousePos), 5);
        if (cropEdge_) model.history.begin(model.state);
        break;
      }
  }
  if (dragging_ != rect.kind) return;
  if (!ImGui::IsMouseDown(dragButton_)) {
    if (cropEdge_) model.history.end(model.state);
    dragging_.reset(), cropEdge_.reset();
    return;
  }
  active_ = true;
  if (cropEdge_ && model.state.render.crop) {
    dragCropEdge(*model.state.render.crop, *cropEdge_, grid, pixelIn(rect, io.MousePos),
                 model.volume());
  } else if (dragButton_ == ImGuiMouseButton_Left) {  // the crosshair follows the pointer
    s.moveCrosshair(grid, rect, io.MousePos.x, io.MousePos.y);
  } else if (dragButton_ == ImGuiMouseButton_Right) {  // window/level: the slices' own
    double units = (model.valueMax() - model.valueMin()) / std::max(rect.height, 1);
    model.slices.windowLevel =
        windowLevelDragged(dragFrom_, io.MousePos.x - dragX_, io.MousePos.y - dragY_, units);
  } else {
    s.pan(grid, rect.kind, io.MouseDelta.x, io.MouseDelta.y);
  }
}

void SlicePanel::overlay(const ViewerModel& model, const ViewRect& rect, const SliceGrid& grid,
                         bool hovered) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  ImVec2 o(float(rect.x), float(rect.y));
  // The crosshair: its point projected on this plane, two lines through it.
  glm::dvec2 c = grid.pixelOf(model.sliceState.crosshair) + 0.5;
  ImU32 line = ImGui::GetColorU32(ImVec4(0.3f, 0.9f, 1.0f, 0.6f));
  draw->AddLine(ImVec2(o.x + float(c.x), o.y), ImVec2(o.x + float(c.x), o.y + rect.height), line);
  draw->AddLine(ImVec2(o.x, o.y + float(c.y)), ImVec2(o.x + rect.width, o.y + float(c.y)), line);
  // The crop box's section (its edges drag) and the clip plane's line.
  const RenderSettings& r = model.state.render;
  auto screen = [&](glm::dvec2 p) {
    return ImVec2(o.x + float(p.x + 0.5), o.y + float(p.y + 0.5));
  };
  if (r.crop)
    if (auto section = cropSection(grid, *r.crop))
      draw->AddRect(screen((*section)[0]), screen((*section)[1]),
                    ImGui::GetColorU32(ImVec4(0.5f, 1.0f, 0.4f, 0.9f)), 0, 0, 1.5f);
  if (r.clipPlane)
    if (auto ends = clipLine(grid, *r.clipPlane))
      draw->AddLine(screen((*ends)[0]), screen((*ends)[1]),
                    ImGui::GetColorU32(ImVec4(1.0f, 0.4f, 0.9f, 0.9f)), 1.5f);
  // The edges' letters, the position and a scale bar: addSliceAnnotations' layout, the
  // texts drawn with ImGui's font.
  Figure figure;
  addSliceAnnotations(figure, grid, model.slices.align, rect.x, rect.y, true);
  for (const FigureText& t : figure.texts) {
    ImVec2 size = ImGui::CalcTextSize(t.text.c_str());
    float x = float(t.at.x) - (t.align == TextAlign::center  ? 0.5f * size.x
                               : t.align == TextAlign::right ? size.x
                                                             : 0.0f);
    backedText(draw, ImVec2(x, float(t.at.y) - 0.5f * size.y), t.text.c_str());
  }
  for (const FigurePolygon& p : figure.polygons)
    if (p.points.size() == 4)
      draw->AddRectFilled(ImVec2(float(p.points[0].x), float(p.points[0].y)),
                          ImVec2(float(p.points[2].x), float(p.points[2].y)), amber());
  if (!hovered) return;
  // Under the pointer: the value (with the volume's units), the world point, the voxel.
  ImVec2 m = ImGui::GetIO().MousePos;
  glm::dvec3 p = worldUnder(grid, rect, m.x, m.y);
  float v = sampleTrilinear(model.volume(), p);
  glm::dvec3 ijk = glm::round(model.volume().indexFromWorld(p));
  // The volume's units, or HU where the value range is CT's (the TF editor's rule).
  std::string units = model.volume().units;
  if (units.empty() && defaultPresetFor(model.valueMin(), model.valueMax()) == "ct-bone")
    units = "HU";
  char text[160];
  if (!std::isfinite(v))
    std::snprintf(text, sizeof text, "%s  (%.1f, %.1f, %.1f) mm",
                  std::isnan(v) ? "outside" : "not finite (masked)", p.x, p.y, p.z);
  else
    std::snprintf(text, sizeof text, "%.5g %s  (%.1f, %.1f, %.1f) mm  voxel (%.0f, %.0f, %.0f)", v,
                  units.c_str(), p.x, p.y, p.z, ijk.x, ijk.y, ijk.z);
  // Above the bottom edge's letter and scale bar.
  backedText(draw, ImVec2(o.x + 4, o.y + rect.height - 2.8f * ImGui::GetTextLineHeight()), text);
}

}  // namespace volray::view
