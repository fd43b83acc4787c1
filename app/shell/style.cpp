#include "app/shell/style.h"

#include <imgui.h>

#include <filesystem>

#include "app/shell/icons.h"

namespace furrow::app {

namespace {

const char* first_existing(std::initializer_list<const char*> paths) {
  for (const char* p : paths)
    if (std::filesystem::exists(p)) return p;
  return nullptr;
}

}  // namespace

std::string load_fonts(float scale) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  const float size = 15.0f * scale;
  const char* ui = first_existing({"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                   "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf"});
  const char* mono = first_existing({"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"});
  const char* icons = first_existing({"/usr/share/fonts-font-awesome/fonts/fontawesome-webfont.ttf"});
  std::string what;
  if (ui) {
    io.Fonts->AddFontFromFileTTF(ui, size);
    what = ui;
  } else {
    ImFontConfig cfg;
    cfg.SizePixels = 13.0f * scale;
    io.Fonts->AddFontDefault(&cfg);
    what = "ImGui's built-in font (install fonts-dejavu-core for a better one)";
  }
  if (icons && ui) {
    // The glyph range must outlive the atlas build, hence static storage for a constant table.
    static const ImWchar icon_ranges[] = {FURROW_ICON_MIN, FURROW_ICON_MAX, 0};
    ImFontConfig cfg;
    cfg.MergeMode = true;
    cfg.PixelSnapH = true;
    cfg.GlyphMinAdvanceX = size;
    io.Fonts->AddFontFromFileTTF(icons, size * 0.9f, &cfg, icon_ranges);
    what += " + Font Awesome";
  }
  if (mono) io.Fonts->AddFontFromFileTTF(mono, size * 0.95f);
  io.Fonts->Build();
  return what;
}

void apply_theme(const std::string& theme, float scale) {
  ImGuiStyle style;
  if (theme == "light") {
    ImGui::StyleColorsLight(&style);
    style.Colors[ImGuiCol_WindowBg] = ImVec4(0.96f, 0.96f, 0.95f, 1.0f);
    style.Colors[ImGuiCol_ChildBg] = ImVec4(0.93f, 0.93f, 0.92f, 1.0f);
    style.Colors[ImGuiCol_Header] = ImVec4(0.55f, 0.70f, 0.45f, 0.45f);
    style.Colors[ImGuiCol_HeaderHovered] = ImVec4(0.55f, 0.70f, 0.45f, 0.65f);
    style.Colors[ImGuiCol_Tab] = ImVec4(0.82f, 0.84f, 0.80f, 1.0f);
    style.Colors[ImGuiCol_TabActive] = ImVec4(0.62f, 0.76f, 0.52f, 1.0f);
    style.Colors[ImGuiCol_TabHovered] = ImVec4(0.70f, 0.82f, 0.60f, 1.0f);
  } else {
    ImGui::StyleColorsDark(&style);
    ImVec4* c = style.Colors;
    c[ImGuiCol_WindowBg] = ImVec4(0.11f, 0.12f, 0.13f, 1.0f);
    c[ImGuiCol_ChildBg] = ImVec4(0.09f, 0.10f, 0.11f, 1.0f);
    c[ImGuiCol_PopupBg] = ImVec4(0.13f, 0.14f, 0.15f, 0.98f);
    c[ImGuiCol_MenuBarBg] = ImVec4(0.15f, 0.16f, 0.17f, 1.0f);
    c[ImGuiCol_FrameBg] = ImVec4(0.19f, 0.21f, 0.22f, 1.0f);
    c[ImGuiCol_FrameBgHovered] = ImVec4(0.25f, 0.28f, 0.29f, 1.0f);
    c[ImGuiCol_FrameBgActive] = ImVec4(0.29f, 0.33f, 0.34f, 1.0f);
    // A field-green accent: the tool's own colour instead of ImGui's default blue.
    const ImVec4 accent(0.42f, 0.62f, 0.30f, 1.0f);
    c[ImGuiCol_CheckMark] = accent;
    c[ImGuiCol_SliderGrab] = accent;
    c[ImGuiCol_SliderGrabActive] = ImVec4(0.52f, 0.74f, 0.38f, 1.0f);
    c[ImGuiCol_Button] = ImVec4(0.23f, 0.27f, 0.24f, 1.0f);
    c[ImGuiCol_ButtonHovered] = ImVec4(0.32f, 0.42f, 0.28f, 1.0f);
    c[ImGuiCol_ButtonActive] = ImVec4(0.38f, 0.52f, 0.30f, 1.0f);
    c[ImGuiCol_Header] = ImVec4(0.30f, 0.40f, 0.25f, 0.55f);
    c[ImGuiCol_HeaderHovered] = ImVec4(0.35f, 0.48f, 0.28f, 0.75f);
    c[ImGuiCol_HeaderActive] = ImVec4(0.40f, 0.55f, 0.30f, 0.90f);
    c[ImGuiCol_Tab] = ImVec4(0.16f, 0.18f, 0.18f, 1.0f);
    c[ImGuiCol_TabHovered] = ImVec4(0.35f, 0.48f, 0.28f, 1.0f);
    c[ImGuiCol_TabActive] = ImVec4(0.28f, 0.38f, 0.23f, 1.0f);
    c[ImGuiCol_TabUnfocused] = c[ImGuiCol_Tab];
    c[ImGuiCol_TabUnfocusedActive] = c[ImGuiCol_TabActive];
    c[ImGuiCol_TitleBg] = ImVec4(0.13f, 0.14f, 0.15f, 1.0f);
    c[ImGuiCol_TitleBgActive] = ImVec4(0.17f, 0.20f, 0.18f, 1.0f);
    c[ImGuiCol_PlotHistogram] = accent;
    c[ImGuiCol_Separator] = ImVec4(0.25f, 0.27f, 0.28f, 1.0f);
  }
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.TabRounding = 3.0f;
  style.ScrollbarRounding = 3.0f;
  style.WindowBorderSize = 1.0f;
  style.FramePadding = ImVec2(6, 4);
  style.ItemSpacing = ImVec2(8, 6);
  style.WindowPadding = ImVec2(8, 8);
  style.ScaleAllSizes(scale);
  ImGui::GetStyle() = style;
}

}  // namespace furrow::app
