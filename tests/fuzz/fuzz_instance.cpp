// libFuzzer target: the instance parser (ParseInstance) on arbitrary bytes.
//
// The contract checked (docs/outputs.md, instance.h): every input either parses or throws
// holdfast::InputError whose message is one line starting with the source name. Any other
// exception escapes and libFuzzer reports it (it would be exit 3, "internal error", instead of
// exit 2); ASan and UBSan report memory errors and undefined behaviour. Relative DXF and
// catalogue paths resolve against tests/bad_input, so the seeds from there reach ../dxf/*.dxf.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.h"
#include "holdfast/io/instance.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.json";
  try {
    const holdfast::Instance inst =
        holdfast::ParseInstance(text, source, HOLDFAST_SOURCE_DIR "/tests/bad_input");
    for (const auto& w : inst.warnings)
      if (w.find('\n') != std::string::npos) {
        std::fprintf(stderr, "warning of more than one line: %s\n", w.c_str());
        std::abort();
      }
  } catch (const holdfast::InputError& e) {
    holdfast_fuzz::CheckRejection(e, source);
  }
  return 0;
}
