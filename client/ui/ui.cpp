// ui: the C face of Dear ImGui (see ui.h). The project's one C++ file: each
// function below forwards to ImGui, notes the widget's rectangle for tests,
// and turns ImGui's booleans into the UI_CHANGED / UI_DONE flags.
#include "ui/ui.h"

#include "ui/theme.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace {

const int UI_MAX_RECTS = 512;
const int UI_LABEL_MAX = 64;

struct UiRect {
    char label[UI_LABEL_MAX];
    float x, y, w, h;
    float vx0, vy0, vx1, vy1; // where it can be seen: its window's clip, on the display
};

struct UiLine {
    char panel[UI_LABEL_MAX];
    char text[UI_KEPT_TEXT];
};

// ImGui's own state is global; so is what this wrapper adds to it. Two
// tables of rectangles, and of kept lines: the frame being built, and the
// last one finished (what ui_rect and ui_drawn answer from).
struct UiState {
    GLFWwindow *window;
    int started;
    int pressed[WIN_BUTTONS]; // pressed since the last frame began
    int building, done;
    UiRect rect[2][UI_MAX_RECTS];
    int rect_count[2];
    int keep;                 // ui_keep_text
    char panel[UI_LABEL_MAX]; // the title of the panel being drawn
    UiLine line[2][UI_KEPT_LINES];
    int line_count[2];
};
UiState ui;

// A line of text drawn in the panel being built, when tests keep them.
void ui_keepv(const char *fmt, va_list ap)
{
    int t = ui.building;
    if (!ui.keep || ui.line_count[t] >= UI_KEPT_LINES)
        return;
    UiLine *l = &ui.line[t][ui.line_count[t]++];
    std::snprintf(l->panel, sizeof l->panel, "%s", ui.panel);
    std::vsnprintf(l->text, sizeof l->text, fmt, ap);
}

// A theme colour as ImGui takes it, and packed as IM_COL32 packs it (the
// style's alpha left out).
ImVec4 ui_color(ThemeId id)
{
    return ImVec4(theme[id].r, theme[id].g, theme[id].b, theme[id].a);
}

ImU32 ui_u32(ThemeId id)
{
    return ImGui::ColorConvertFloat4ToU32(ui_color(id));
}

void ui_keep(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ui_keepv(fmt, ap);
    va_end(ap);
}

void ui_note(const char *label)
{
    int t = ui.building;
    if (ui.rect_count[t] >= UI_MAX_RECTS)
        return;
    UiRect *r = &ui.rect[t][ui.rect_count[t]++];
    // "text###id": ImGui's id is "###id" alone (the text changes), and so is
    // the name ui_rect finds it by.
    const char *id = std::strstr(label, "###");
    std::snprintf(r->label, sizeof r->label, "%s", id ? id : label);
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    r->x = a.x;
    r->y = a.y;
    r->w = b.x - a.x;
    r->h = b.y - a.y;
    // The window's clip rectangle (a scrolling region's inside its window's)
    // cut to the display.
    ImDrawList *dl = ImGui::GetWindowDrawList();
    ImVec2 c0 = dl->GetClipRectMin(), c1 = dl->GetClipRectMax();
    ImVec2 d = ImGui::GetIO().DisplaySize;
    r->vx0 = c0.x > 0.0f ? c0.x : 0.0f;
    r->vy0 = c0.y > 0.0f ? c0.y : 0.0f;
    r->vx1 = c1.x < d.x ? c1.x : d.x;
    r->vy1 = c1.y < d.y ? c1.y : d.y;
}

const UiRect *ui_find_rect(const char *label)
{
    int t = ui.done;
    for (int i = 0; i < ui.rect_count[t]; i++)
        if (std::strcmp(ui.rect[t][i].label, label) == 0)
            return &ui.rect[t][i];
    return nullptr;
}

int ui_flags(bool changed)
{
    return (changed ? UI_CHANGED : 0) | (ImGui::IsItemDeactivatedAfterEdit() ? UI_DONE : 0);
}

} // namespace

extern "C" {

int ui_init(Win *win, const char *font_path, Err *e)
{
    std::memset(&ui, 0, sizeof ui);
    FILE *f = std::fopen(font_path, "rb");
    if (!f)
        return err_set(e, ERR_IO, "cannot read the font %s", font_path);
    std::fclose(f);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO &io = ImGui::GetIO();
    io.IniFilename = nullptr; // the layout is fixed: nothing to keep between runs
    io.LogFilename = nullptr;
    // High DPI: the content scale says how much bigger the user wants things;
    // pixels per window unit (2 on a Retina Mac, 1 on X11, where the window
    // itself grows) says how much of that the window units already carry.
    // The font is rasterised for the framebuffer's pixels, and laid out in
    // window units.
    float scale = win->content_scale > 0.0f ? win->content_scale : 1.0f;
    float pixels = win->width > 0 ? (float)win->fb_width / (float)win->width : 1.0f;
    if (!(pixels >= 0.5f && pixels <= 8.0f))
        pixels = 1.0f;
    io.Fonts->AddFontFromFileTTF(font_path, UI_FONT_PX * scale);
    io.FontGlobalScale = 1.0f / pixels;
    ImGui::StyleColorsDark(); // under the theme (theme.h): ImGui's own dark colours
    ImGuiStyle &style = ImGui::GetStyle();
    style.WindowRounding = 4.0f;
    style.FrameRounding = 3.0f;
    style.GrabRounding = 3.0f;
    style.ScaleAllSizes(scale / pixels);
    ui.window = win->glfw;
    ImGui_ImplGlfw_InitForOpenGL(win->glfw, false);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    ui.started = 1;
    return ERR_OK;
}

void ui_shutdown(void)
{
    if (!ui.started)
        return;
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    ui.started = 0;
}

void ui_input(const WinEvent *events, int count)
{
    for (int i = 0; i < count; i++) {
        const WinEvent *ev = &events[i];
        switch (ev->type) {
        case WIN_EV_KEY:
            ImGui_ImplGlfw_KeyCallback(ui.window, ev->key, ev->scancode, ev->action, ev->mods);
            break;
        case WIN_EV_CHAR: ImGui_ImplGlfw_CharCallback(ui.window, ev->codepoint); break;
        case WIN_EV_SCROLL: ImGui_ImplGlfw_ScrollCallback(ui.window, ev->x, ev->y); break;
        case WIN_EV_BUTTON:
            if (ev->key >= 0 && ev->key < WIN_BUTTONS && ev->action == GLFW_PRESS)
                ui.pressed[ev->key] = 1;
            break;
        case WIN_EV_MOVE:
        case WIN_EV_FOCUS: break;
        }
    }
}

void ui_frame_begin(const Win *win, float dt)
{
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGuiIO &io = ImGui::GetIO();
    // The cursor and the buttons as the Win saw them (real or synthetic); a
    // press shorter than a frame still counts as held for this one.
    io.MousePos = ImVec2((float)win->cursor_x, (float)win->cursor_y);
    for (int b = 0; b < WIN_BUTTONS; b++) {
        io.MouseDown[b] = win->button_down[b] || ui.pressed[b];
        ui.pressed[b] = 0;
    }
    if (dt > 0.0f)
        io.DeltaTime = dt;
    ui.building = ui.done ^ 1;
    ui.rect_count[ui.building] = 0;
    ui.line_count[ui.building] = 0;
    ImGui::NewFrame();
}

void ui_frame_end(void)
{
    ui.done = ui.building;
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

int ui_wants_mouse(void)
{
    return ImGui::GetIO().WantCaptureMouse;
}

int ui_wants_keyboard(void)
{
    return ImGui::GetIO().WantCaptureKeyboard;
}

float ui_line_height(void)
{
    return ImGui::GetFrameHeightWithSpacing();
}

int ui_rect(const char *label, float *x, float *y, float *w, float *h)
{
    const UiRect *r = ui_find_rect(label);
    if (!r)
        return ERR_NOTFOUND;
    *x = r->x;
    *y = r->y;
    *w = r->w;
    *h = r->h;
    return ERR_OK;
}

int ui_rect_view(const char *label, float *x, float *y, float *w, float *h)
{
    const UiRect *r = ui_find_rect(label);
    if (!r)
        return ERR_NOTFOUND;
    *x = r->vx0;
    *y = r->vy0;
    *w = r->vx1 - r->vx0;
    *h = r->vy1 - r->vy0;
    return ERR_OK;
}

void ui_keep_text(int on)
{
    ui.keep = on != 0;
}

const char *ui_drawn(const char *panel, int n)
{
    int t = ui.done;
    for (int i = 0; i < ui.line_count[t]; i++) {
        const UiLine *l = &ui.line[t][i];
        if (std::strcmp(l->panel, panel) == 0 && n-- == 0)
            return l->text;
    }
    return nullptr;
}

int ui_begin(const char *title, float x, float y, float w, float h, int flags)
{
    std::snprintf(ui.panel, sizeof ui.panel, "%s", title);
    ImGuiWindowFlags f = 0;
    if (flags & UI_WIN_FIXED)
        f |= ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
    if (flags & UI_WIN_AUTOSIZE)
        f |= ImGuiWindowFlags_AlwaysAutoResize;
    if (flags & UI_WIN_NO_TITLE)
        f |= ImGuiWindowFlags_NoTitleBar;
    if (flags & UI_WIN_TRANSPARENT)
        ImGui::SetNextWindowBgAlpha(theme[THEME_PANEL_SEE_THROUGH].a);
    if (flags & UI_WIN_NO_INPUT)
        f |= ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoFocusOnAppearing |
             ImGuiWindowFlags_NoBringToFrontOnFocus;
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
    if (flags & UI_WIN_AUTOSIZE)
        ImGui::SetNextWindowSizeConstraints(ImVec2(w, 0.0f), ImVec2(w, h > 0.0f ? h : 1e6f));
    else
        ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
    return ImGui::Begin(title, nullptr, f);
}

void ui_end(void)
{
    ui.panel[0] = '\0';
    ImGui::End();
}

void ui_begin_child(const char *id, float w, float h)
{
    ImGui::BeginChild(id, ImVec2(w, h), false);
}

void ui_end_child(void)
{
    ImGui::EndChild();
}

void ui_text(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextV(fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    ui_keepv(fmt, ap);
    va_end(ap);
}

void ui_text_color(float r, float g, float b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextColoredV(ImVec4(r, g, b, 1.0f), fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    ui_keepv(fmt, ap);
    va_end(ap);
}

void ui_tag(const char *label, float r, float g, float b)
{
    const char *end = std::strstr(label, "##");
    int len = end ? (int)(end - label) : (int)std::strlen(label);
    ImGui::TextColored(ImVec4(r, g, b, 1.0f), "%.*s", len, label);
    ui_note(label);
}

void ui_text_wrapped(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ImGui::TextWrappedV(fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    ui_keepv(fmt, ap);
    va_end(ap);
}

void ui_heading(const char *text)
{
    ImGui::TextColored(ui_color(THEME_HEADING), "%s", text);
    ui_keep("%s", text);
}

void ui_separator(void)
{
    ImGui::Separator();
}

void ui_same_line(void)
{
    ImGui::SameLine();
}

void ui_spacing(void)
{
    ImGui::Spacing();
}

void ui_next_width(float w)
{
    ImGui::SetNextItemWidth(w);
}

void ui_tooltip(const char *text)
{
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", text);
}

void ui_push_id(int id)
{
    ImGui::PushID(id);
}

void ui_pop_id(void)
{
    ImGui::PopID();
}

void ui_begin_disabled(int disabled)
{
    ImGui::BeginDisabled(disabled != 0);
}

void ui_end_disabled(void)
{
    ImGui::EndDisabled();
}

int ui_collapsing(const char *label, int open_at_first)
{
    int open = ImGui::CollapsingHeader(label, open_at_first ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    ui_note(label);
    return open;
}

int ui_button(const char *label)
{
    int hit = ImGui::Button(label);
    ui_note(label);
    return hit;
}

int ui_small_button(const char *label)
{
    int hit = ImGui::SmallButton(label);
    ui_note(label);
    return hit;
}

int ui_radio(const char *label, int active)
{
    int hit = ImGui::RadioButton(label, active != 0);
    ui_note(label);
    return hit;
}

int ui_selectable(const char *label, int selected)
{
    int hit = ImGui::Selectable(label, selected != 0);
    ui_note(label);
    return hit;
}

int ui_checkbox(const char *label, int *v)
{
    bool b = *v != 0;
    bool changed = ImGui::Checkbox(label, &b);
    *v = b;
    ui_note(label);
    return changed ? UI_CHANGED | UI_DONE : 0;
}

int ui_slider(const char *label, float *v, float lo, float hi, const char *fmt)
{
    bool changed = ImGui::SliderFloat(label, v, lo, hi, fmt, ImGuiSliderFlags_AlwaysClamp);
    int flags = ui_flags(changed);
    ui_note(label);
    return flags;
}

int ui_input_text(const char *label, char *buf, size_t size)
{
    bool changed = ImGui::InputText(label, buf, size);
    int flags = ui_flags(changed);
    ui_note(label);
    return flags;
}

int ui_combo(const char *label, int *current, const char *const *items, int count)
{
    bool changed = ImGui::Combo(label, current, items, count);
    ui_note(label);
    return changed ? UI_CHANGED | UI_DONE : 0;
}

void ui_plot(const char *label, const float *values, int count, float vmax, float width,
             float height, float mark, float contact, const char *overlay)
{
    if (width <= 0.0f)
        width = ImGui::GetContentRegionAvail().x;
    ImGui::PlotLines(label, values, count, 0, overlay, 0.0f, vmax, ImVec2(width, height));
    ui_note(label);
    ImDrawList *dl = ImGui::GetWindowDrawList();
    ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    float pad = ImGui::GetStyle().FramePadding.x;
    float x0 = a.x + pad, x1 = b.x - pad;
    if (mark >= 0.0f && mark <= 1.0f) {
        float x = x0 + (x1 - x0) * mark;
        dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), ui_u32(THEME_PLOT_MARK), 1.5f);
    }
    if (contact >= 0.0f && contact <= 1.0f) {
        float x = x0 + (x1 - x0) * contact;
        dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), ui_u32(THEME_PLOT_CONTACT), 2.0f);
    }
}

void ui_label(float x, float y, float r, float g, float b, const char *text)
{
    ImDrawList *dl = ImGui::GetBackgroundDrawList();
    ImU32 shadow = ui_u32(THEME_LABEL_SHADOW);
    ImU32 c = ImGui::GetColorU32(ImVec4(r, g, b, 1.0f));
    dl->AddText(ImVec2(x + 1.0f, y + 1.0f), shadow, text);
    dl->AddText(ImVec2(x, y), c, text);
}

void ui_text_big(float scale, float r, float g, float b, const char *text)
{
    ImGui::SetWindowFontScale(scale);
    ImGui::TextColored(ImVec4(r, g, b, 1.0f), "%s", text);
    ImGui::SetWindowFontScale(1.0f);
    ui_keep("%s", text);
}

void ui_bar(float fraction, float w, float h, float r, float g, float b, const char *text)
{
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImVec4(r, g, b, 1.0f));
    ImGui::ProgressBar(fraction, ImVec2(w > 0.0f ? w : -1.0f, h), text);
    ImGui::PopStyleColor();
    if (text)
        ui_keep("%s", text);
}

void ui_segments(const float *length, const float (*rgb)[3], int count, float w, float h,
                 float marker)
{
    if (w <= 0.0f)
        w = ImGui::GetContentRegionAvail().x;
    ImVec2 at = ImGui::GetCursorScreenPos();
    ImDrawList *dl = ImGui::GetWindowDrawList();
    float total = 0.0f;
    for (int i = 0; i < count; i++)
        total += length[i] > 0.0f ? length[i] : 0.0f;
    float x = at.x;
    for (int i = 0; i < count && total > 0.0f; i++) {
        float seg = w * (length[i] > 0.0f ? length[i] : 0.0f) / total;
        ImU32 c = ImGui::GetColorU32(ImVec4(rgb[i][0], rgb[i][1], rgb[i][2], 1.0f));
        dl->AddRectFilled(ImVec2(x, at.y), ImVec2(x + seg - 1.0f, at.y + h), c);
        x += seg;
    }
    if (marker >= 0.0f && marker <= 1.0f) {
        float mx = at.x + w * marker;
        dl->AddLine(ImVec2(mx, at.y - 2.0f), ImVec2(mx, at.y + h + 2.0f),
                    ui_u32(THEME_SEGMENT_MARKER), 2.0f);
    }
    ImGui::Dummy(ImVec2(w, h));
}

} // extern "C"
