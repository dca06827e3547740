#pragma once
// The font of the VTK views' 2D texts (titles, legends, colour bars): DejaVu Sans from the system
// (Debian's fonts-dejavu-core), whose glyphs include the Greek letters the studio writes (τx), where
// VTK's built-in fonts have none. Without it, VTK's built-in font and "tau_x" for τx.
#include <QString>
#include <string>

class vtkTextProperty;

namespace mavrisk::widgets {

// The font file found ("" when none): the first existing of the usual install paths of DejaVu Sans.
const std::string& studioFontFile();
// Draws `property`'s text with that font, when found.
void useStudioFont(vtkTextProperty* property);
// `text` as a VTK 2D text can show it: unchanged with the studio's font, else τ written as "tau_".
QString vtkDrawableText(const QString& text);

}  // namespace mavrisk::widgets
