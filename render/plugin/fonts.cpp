#include "fonts.hpp"

#include <filesystem>

#include <vtkTextProperty.h>

namespace shaker::render {

void use_dejavu(vtkTextProperty* text, int size, double r, double g, double b) {
  static const bool have_dejavu = std::filesystem::exists(dejavu_sans);
  if (have_dejavu) {
    text->SetFontFamily(VTK_FONT_FILE);
    text->SetFontFile(dejavu_sans);
  } else {
    text->SetFontFamilyToArial();
  }
  text->SetFontSize(size);
  text->SetColor(r, g, b);
  text->SetBold(false);
  text->SetItalic(false);
  text->SetShadow(false);
}

}  // namespace shaker::render
