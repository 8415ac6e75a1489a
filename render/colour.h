// Colours of the figure set. The bead colours follow the paper's photographs (Figs. 5-7, 14):
// big beads golden, small beads mauve, on a dark background.
#pragma once

#include <cstdint>

namespace drumseg::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

inline constexpr Rgb kGolden{212, 175, 55};      // big beads (species 0)
inline constexpr Rgb kMauve{176, 96, 160};       // small beads (species 1)
inline constexpr Rgb kDarkBackground{10, 10, 14};  // behind the drum, as in the photos
inline constexpr Rgb kDrumInterior{24, 24, 30};  // empty space inside the drum
inline constexpr Rgb kRim{150, 150, 160};        // drum wall and labels' frame
inline constexpr Rgb kLabelText{235, 235, 235};  // text on dark figures

// Series colours for charts (on white): distinguishable, colour-blind-safe order (Okabe-Ito).
inline constexpr Rgb kSeriesPalette[] = {
    {0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
    {230, 159, 0}, {86, 180, 233}, {0, 0, 0},    {240, 228, 66}};
inline constexpr int kSeriesPaletteSize = sizeof(kSeriesPalette) / sizeof(kSeriesPalette[0]);

}  // namespace drumseg::render
