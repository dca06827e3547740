#include "widgets/common/vtk_fonts.h"

#include <vtkTextProperty.h>

#include <filesystem>

namespace mavrisk::widgets {

const std::string& studioFontFile() {
    static const std::string file = [] {
        // Debian and Ubuntu, Fedora, Arch, openSUSE.
        for (const char* candidate :
             {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
              "/usr/share/fonts/TTF/DejaVuSans.ttf", "/usr/share/fonts/truetype/DejaVuSans.ttf"}) {
            std::error_code error;
            if (std::filesystem::is_regular_file(candidate, error)) return std::string(candidate);
        }
        return std::string();
    }();
    return file;
}

void useStudioFont(vtkTextProperty* property) {
    if (studioFontFile().empty()) return;
    property->SetFontFamily(VTK_FONT_FILE);
    property->SetFontFile(studioFontFile().c_str());
}

QString vtkDrawableText(const QString& text) {
    if (!studioFontFile().empty()) return text;
    QString ascii = text;
    return ascii.replace(QStringLiteral("τ"), QStringLiteral("tau_"));
}

}  // namespace mavrisk::widgets
