/* theme: the colour table (see theme.h). */
#include "ui/theme.h"

/* clang-format off */
#define GRAY(v) {v, v, v, 1.0f}
#define RGB(r, g, b) {r, g, b, 1.0f}
#define U8(r, g, b, a) {(r) / 255.0f, (g) / 255.0f, (b) / 255.0f, (a) / 255.0f}
/* clang-format on */

const ThemeColor theme[THEME_COUNT] = {
    [THEME_HEADING] = RGB(1.0f, 0.80f, 0.40f),
    [THEME_ERROR] = RGB(1.0f, 0.45f, 0.4f),
    [THEME_GOOD] = RGB(0.5f, 1.0f, 0.5f),
    [THEME_WORSE] = RGB(1.0f, 0.6f, 0.5f),
    [THEME_BUSY] = RGB(1.0f, 0.85f, 0.4f),
    [THEME_DIM] = GRAY(0.7f),
    [THEME_NOTE] = GRAY(0.65f),
    [THEME_HINT] = GRAY(0.6f),
    [THEME_LIST_HEAD] = GRAY(0.8f),
    [THEME_KEYS] = GRAY(0.55f),
    [THEME_EMPTY] = GRAY(0.45f),
    [THEME_BONE_SELECTED] = RGB(1.0f, 0.85f, 0.35f),
    [THEME_LIMIT] = RGB(1.0f, 0.5f, 0.3f),
    [THEME_CONTACT] = RGB(1.0f, 0.55f, 0.45f),
    [THEME_LABEL_START] = RGB(0.5f, 0.7f, 1.0f),
    [THEME_LABEL_END] = RGB(1.0f, 0.65f, 0.3f),
    [THEME_LABEL_HIT] = RGB(1.0f, 0.4f, 0.35f),
    [THEME_LABEL_BONE] = RGB(1.0f, 0.9f, 0.5f),
    [THEME_CLOCK] = GRAY(1.0f),
    [THEME_BANNER] = RGB(1.0f, 0.85f, 0.4f),
    [THEME_PHASE_STARTUP] = RGB(0.95f, 0.75f, 0.25f),
    [THEME_PHASE_ACTIVE] = RGB(0.95f, 0.30f, 0.25f),
    [THEME_PHASE_RECOVERY] = RGB(0.35f, 0.55f, 0.95f),
    [THEME_CHAIN_FRESH] = GRAY(0.92f),
    [THEME_CHAIN_NOW] = RGB(0.45f, 1.0f, 0.45f),
    [THEME_CHAIN_QUEUED] = RGB(1.0f, 0.85f, 0.3f),
    [THEME_CHAIN_SOON] = RGB(0.8f, 0.8f, 0.5f),
    [THEME_LOG_MINE] = GRAY(1.0f),
    [THEME_LOG_OTHER] = GRAY(0.75f),
    [THEME_LOG_MATCH] = RGB(0.75f, 0.75f, 0.6f),
    [THEME_VERIFIED] = RGB(0.45f, 1.0f, 0.45f),
    [THEME_HASH] = GRAY(0.75f),
    [THEME_PLOT_MARK] = U8(255, 210, 60, 255),
    [THEME_PLOT_CONTACT] = U8(240, 60, 50, 255),
    [THEME_LABEL_SHADOW] = U8(0, 0, 0, 200),
    [THEME_SEGMENT_MARKER] = U8(255, 255, 255, 255),
    [THEME_PANEL_SEE_THROUGH] = {0.0f, 0.0f, 0.0f, 0.55f},
};

ThemeColor theme_health(float frac)
{
    /* Two straight pieces: (0.9, 0.2) red-green at empty, (0.9, 0.8) at half,
     * (0.3, 0.8) at full; blue 0.2 throughout. */
    ThemeColor c = {frac < 0.5f ? 0.9f : 0.9f - (frac - 0.5f) * 1.2f,
                    frac > 0.5f ? 0.8f : 0.2f + frac * 1.2f, 0.2f, 1.0f};
    return c;
}
