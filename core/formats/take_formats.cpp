#include "core/formats/take_formats.h"

#include <filesystem>
#include <fstream>
#include <vector>

#include "core/formats/take_c3d.h"
#include "core/formats/take_maya.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
const std::vector<TakeReader>& readers() {
  static const std::vector<TakeReader> list = {
      {"TRC",
       [](const std::string& path, const std::string& head) {
         return fileExtension(path) == "trc" || head.rfind("PathFileType", 0) == 0;
       },
       readTakeTrc},
      {"CSV",
       [](const std::string& path, const std::string&) {
         return fileExtension(path) == "csv" || fileExtension(path) == "txt";
       },
       readTakeCsv},
      {"Maya ASCII (.ma)",
       [](const std::string& path, const std::string& head) {
         return fileExtension(path) == "ma" || head.rfind("//Maya ASCII", 0) == 0;
       },
       [](const std::string& path, const TakeLoadOptions& options) { return readTakeMaya(path, options); }},
      {"C3D",
       [](const std::string& path, const std::string& head) {
         // Header byte 1: first parameter block (2 or more, a control character, so text files do not match);
         // byte 2: 0x50; the header alone is a full 512-byte block.
         const auto block = head.empty() ? 0u : static_cast<unsigned char>(head[0]);
         return fileExtension(path) == "c3d" || (head.size() >= 512 && block >= 2 && block < 32 && head[1] == 0x50);
       },
       [](const std::string& path, const TakeLoadOptions& options) { return readTakeC3d(path, options); }},
  };
  return list;
}
}  // namespace

const TakeReader* findTakeReader(const std::string& path) {
  requireRegularFile(path, "take");  // before opening: a FIFO would block, a device never end
  std::ifstream in(path, std::ios::binary);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  for (const auto& r : readers())
    if (r.recognises(path, head)) return &r;
  return nullptr;
}

std::string takeFormatList() {
  std::string out;
  for (const auto& r : readers())
    if (r.name != "CSV" && r.name != "TRC") out += ", " + r.name;
  return out;
}

}  // namespace blendmap::core
