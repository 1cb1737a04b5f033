// libFuzzer target: the DXF face reader (ParseDxfFace, dxflib + loop joining + ValidateFace) on
// arbitrary bytes.
//
// The contract checked (dxf_face.h): every input either gives a face that ValidateFace accepts
// again unchanged, or throws holdfast::InputError whose message is one line naming the file.
// Any other exception escapes and libFuzzer reports it; ASan and UBSan report memory errors and
// undefined behaviour, in holdfast's code (dxflib itself is the uninstrumented system library).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.h"
#include "holdfast/io/dxf_face.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.dxf";
  try {
    const holdfast::DxfFace dxf = holdfast::ParseDxfFace(text, source);
    holdfast::Face again = dxf.face;
    const holdfast::FaceCheck check = holdfast::ValidateFace(&again);
    if (!check.ok() || !check.warnings.empty() || again.outer != dxf.face.outer ||
        again.holes != dxf.face.holes) {
      std::fprintf(stderr, "ParseDxfFace returned a face that ValidateFace changes: %s\n",
                   check.ok() ? "normalised again" : check.problem.c_str());
      std::abort();
    }
  } catch (const holdfast::InputError& e) {
    holdfast_fuzz::CheckRejection(e, source);
  }
  return 0;
}
