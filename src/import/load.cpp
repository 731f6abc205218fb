#include "asekit/import/load.h"

#include "asekit/ase/parser.h"
#include "asekit/core/file.h"
#include "asekit/import/import_ase.h"
#include "asekit/import/import_gltf.h"
#include "asekit/import/import_x.h"
#include "asekit/x/parser.h"

namespace asekit {

namespace {
void drop_before_cb(void* user, std::size_t offset) { static_cast<FileBytes*>(user)->drop_before(offset); }
}  // namespace

const char* to_string(ModelFormat f) {
  switch (f) {
    case ModelFormat::kAse: return "ase";
    case ModelFormat::kX: return "x";
    case ModelFormat::kGltf: return "gltf";
    case ModelFormat::kUnknown: break;
  }
  return "unknown";
}

ModelFormat detect_model_format(std::string_view bytes) {
  if (x::looks_like_x(bytes)) return ModelFormat::kX;
  if (ase::looks_like_ase(bytes)) return ModelFormat::kAse;
  if (looks_like_gltf(bytes)) return ModelFormat::kGltf;
  return ModelFormat::kUnknown;
}

Axes native_axes(ModelFormat f) {
  switch (f) {
    case ModelFormat::kX: return native_axes(SourceFormat::kX);
    case ModelFormat::kGltf: return native_axes(SourceFormat::kGltf);
    case ModelFormat::kAse:
    case ModelFormat::kUnknown: break;
  }
  return native_axes(SourceFormat::kAse);
}

bool load_model_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags,
                     ModelFormat expect, ModelFormat* detected) {
  if (diags.file().empty()) diags.set_file(path);
  FileBytes bytes;
  std::string error;
  if (!bytes.open(path, &error)) {
    diags.error("scene.open", SourceLoc{}, "cannot read '" + printable(path) + "': " + error);
    return false;
  }
  const ModelFormat format = detect_model_format(bytes.view());
  if (detected) *detected = format;
  if (format == ModelFormat::kUnknown || (expect != ModelFormat::kUnknown && format != expect)) {
    std::string what = expect == ModelFormat::kAse    ? "an ASE file"
                       : expect == ModelFormat::kX    ? "an X file"
                       : expect == ModelFormat::kGltf ? "a glTF file"
                                                      : "a model file asekit reads (ASE, X or glTF)";
    diags.error("scene.format", SourceLoc{}, (bytes.size() == 0 ? "empty file: not " : "not ") + what);
    return false;
  }
  ImportOptions opt = options;
  if (opt.model_path.empty()) opt.model_path = path;
  if (opt.axes_from_format) opt.axes = native_axes(format);
  bool truncated = false;
  if (format == ModelFormat::kAse) {
    // Pages already parsed are released as the parser goes, so resident memory
    // tracks the document, not the file.
    const ase::Document doc = ase::parse(bytes.view(), diags, {}, &drop_before_cb, &bytes);
    truncated = bytes.truncated();
    bytes = FileBytes();  // the document owns its data
    out = import_ase(doc, opt, diags);
  } else if (format == ModelFormat::kX) {
    const x::Document doc = x::parse(bytes.view(), diags);
    truncated = bytes.truncated();
    bytes = FileBytes();
    out = import_x(doc, opt, diags);
  } else {
    out = import_gltf(bytes.view(), opt, diags);
    truncated = bytes.truncated();
  }
  if (truncated) {
    diags.error("scene.truncated", SourceLoc{},
                "'" + printable(path) + "' shrank while it was read; what was read past its new end is not the file");
    return false;
  }
  return true;
}

bool load_ase_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags) {
  return load_model_file(path, options, out, diags, ModelFormat::kAse);
}

bool load_x_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags) {
  return load_model_file(path, options, out, diags, ModelFormat::kX);
}

bool load_gltf_file(const std::string& path, const ImportOptions& options, Scene& out, Diagnostics& diags) {
  return load_model_file(path, options, out, diags, ModelFormat::kGltf);
}

}  // namespace asekit
