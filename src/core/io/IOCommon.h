#pragma once
// Shared pieces of hepatica::io: the one exception readers and writers throw,
// write options, file-kind detection, and helpers the format files use
// (atomic writes, capture of VTK error output). No ITK here.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

class vtkObject;

namespace hepatica::io {

/// Every reader/writer failure caused by the file or its path.
/// what() is "<path>: <reason>".
struct IOError : std::runtime_error {
  IOError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": " + reason), path(path), reason(reason) {}
  std::string path;
  std::string reason;
};

struct WriteOptions {
  /// gzip/zlib compression where the format has it (NRRD, NIfTI .gz, MetaImage, VTP).
  bool compress = true;
  /// Files the caller is reading from; writing over any of them is refused.
  std::vector<std::string> protectedInputs;
};

enum class FileKind { Volume, Segmentation, Model, Markups, DicomDirectory, SceneBundle, Unknown };
std::string toString(FileKind k);

/// What a path holds, decided by extension (and for .nrrd/.nhdr by looking
/// for Segment0_ keys in the header). Directories: SceneBundle when they hold
/// scene.json, else DicomDirectory.
FileKind detectFileKind(const std::string& path);

namespace detail {

/// Lower-case full extension as used for format choice: ".nii.gz",
/// ".seg.nrrd", ".mrk.json", ".nrrd", ... (empty when none).
std::string fullExtension(const std::string& path);
bool endsWith(const std::string& s, const std::string& suffix);
std::string lower(std::string s);

/// Throws IOError("file not found") / ("is a directory") / ("empty file").
void requireReadableFile(const std::string& path);
/// First `n` bytes of a file (fewer when shorter); empty on failure.
std::string readPrefix(const std::string& path, size_t n);

/// Writes a file (and any companion files a format writes beside it) in a
/// temporary folder inside the target folder, then renames each file into
/// place, companions first and the named file last. Destroying an
/// uncommitted writer removes everything it wrote.
class AtomicWrite {
public:
  AtomicWrite(const std::string& target, const WriteOptions& options);
  ~AtomicWrite();
  /// Where the format writer must write (same file name as the target).
  const std::string& tempPath() const { return tempPath_; }
  void commit();
  AtomicWrite(const AtomicWrite&) = delete;
  AtomicWrite& operator=(const AtomicWrite&) = delete;

private:
  std::string target_;
  std::filesystem::path tempDir_;
  std::string tempPath_;
  std::vector<std::string> protected_;
  bool committed_ = false;
};

/// Throws IOError when `path` (canonically) equals one of the protected inputs.
void checkNotProtected(const std::string& path, const std::vector<std::string>& protectedInputs);

/// A unique name for temporary files of this process.
std::string uniqueToken();

/// Collects VTK error and warning messages while alive, both from observed
/// objects (ErrorEvent) and from the global vtkOutputWindow, so that VTK
/// readers neither print to the console nor fail silently.
class VtkErrorCapture {
public:
  VtkErrorCapture();
  ~VtkErrorCapture();
  void watch(vtkObject* object);
  bool hasError() const { return !errors_.empty(); }
  /// First error, trimmed to one line without VTK's source location.
  std::string firstError() const;
  void addError(const std::string& text) {
    if (errors_.size() < 8) errors_.push_back(text);  // readers may repeat one error millions of times
  }
  VtkErrorCapture(const VtkErrorCapture&) = delete;
  VtkErrorCapture& operator=(const VtkErrorCapture&) = delete;

private:
  std::vector<std::string> errors_;
  VtkErrorCapture* previous_ = nullptr;
  struct Observers;
  std::unique_ptr<Observers> observers_;
};

} // namespace detail
} // namespace hepatica::io
