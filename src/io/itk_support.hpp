#pragma once
// Shared by the two ITK translation units (include only from those: it pulls in ITK headers).
#include <itkImageIOBase.h>
#include <itkOutputWindow.h>

#include <string>

#include "core/math.hpp"
#include "io/file_type.hpp"

namespace ll::io::detail {

// Swallows ITK's console output (warnings are either harmless or reported as our errors).
class QuietOutputWindow : public itk::OutputWindow {
 public:
  ITK_DISALLOW_COPY_AND_MOVE(QuietOutputWindow);
  using Self = QuietOutputWindow;
  using Superclass = itk::OutputWindow;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self)
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char*) override {}
  void DisplayWarningText(const char*) override {}
  void DisplayGenericOutputText(const char*) override {}
  void DisplayDebugText(const char*) override {}

 protected:
  QuietOutputWindow() = default;
  ~QuietOutputWindow() override = default;
};

void quietItkOutput();
bool itkComponentToFileType(itk::IOComponentEnum c, FileType& out);
// ITK's LPS geometry (origin, direction, spacing) as a RAS+ worldFromVoxel.
Mat4 rasFromItk(const itk::ImageIOBase& io, unsigned numberOfDimensions);

inline std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace ll::io::detail
