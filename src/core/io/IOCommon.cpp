#include "io/IOCommon.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <fstream>
#include <mutex>
#include <system_error>
#include <unistd.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

namespace fs = std::filesystem;

namespace hepatica::io {

std::string toString(FileKind k) {
  switch (k) {
  case FileKind::Volume: return "Volume";
  case FileKind::Segmentation: return "Segmentation";
  case FileKind::Model: return "Model";
  case FileKind::Markups: return "Markups";
  case FileKind::DicomDirectory: return "DicomDirectory";
  case FileKind::SceneBundle: return "SceneBundle";
  case FileKind::Unknown: return "Unknown";
  }
  return "Unknown";
}

FileKind detectFileKind(const std::string& path) {
  using detail::fullExtension;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return fs::exists(fs::path(path) / "scene.json", ec) ? FileKind::SceneBundle : FileKind::DicomDirectory;
  const std::string ext = fullExtension(path);
  if (ext == ".seg.nrrd" || ext == ".seg.nhdr") return FileKind::Segmentation;
  if (ext == ".nrrd" || ext == ".nhdr") {
    // Slicer also writes segmentations as plain .nrrd; their header has SegmentN_ keys.
    const std::string head = detail::readPrefix(path, 64 * 1024);
    const size_t end = head.find("\n\n");
    return head.substr(0, end).find("Segment0_") != std::string::npos ? FileKind::Segmentation : FileKind::Volume;
  }
  if (ext == ".nii" || ext == ".nii.gz" || ext == ".mha" || ext == ".mhd" || ext == ".dcm") return FileKind::Volume;
  if (ext == ".vtk" || ext == ".vtp" || ext == ".stl" || ext == ".obj" || ext == ".ply") return FileKind::Model;
  if (ext == ".mrk.json" || ext == ".json" || ext == ".csv") return FileKind::Markups;
  if (ext == ".zip" || ext == ".hepatica") return FileKind::SceneBundle;
  return FileKind::Unknown;
}

namespace detail {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string fullExtension(const std::string& path) {
  const std::string name = lower(fs::path(path).filename().string());
  // Double extensions that name one format.
  for (const char* e : {".nii.gz", ".seg.nrrd", ".seg.nhdr", ".mrk.json"})
    if (endsWith(name, e) && name.size() > std::char_traits<char>::length(e)) return e;
  return lower(fs::path(path).extension().string());
}

void requireReadableFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path, "file not found");
  if (fs::is_directory(path, ec)) throw IOError(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path, "cannot open file for reading");
  if (fs::file_size(path, ec) == 0) throw IOError(path, "empty file");
}

std::string readPrefix(const std::string& path, size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::string buf(n, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(n));
  buf.resize(static_cast<size_t>(in.gcount()));
  return buf;
}

std::string uniqueToken() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(++counter);
}

void checkNotProtected(const std::string& path, const std::vector<std::string>& protectedInputs) {
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(fs::absolute(path), ec);
  for (const auto& p : protectedInputs) {
    const fs::path in = fs::weakly_canonical(fs::absolute(p), ec);
    if (in == target) throw IOError(path, "refusing to overwrite input file " + p);
  }
}

// --- AtomicWrite ----------------------------------------------------------
AtomicWrite::AtomicWrite(const std::string& target, const WriteOptions& options)
    : target_(target), protected_(options.protectedInputs) {
  checkNotProtected(target, protected_);
  fs::path t(target);
  if (t.filename().empty()) throw IOError(target, "no file name given");
  fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IOError(target, "folder does not exist: " + dir.string());
  if (fs::is_directory(t, ec)) throw IOError(target, "is a directory");
  tempDir_ = dir / (".hepatica-tmp-" + uniqueToken());
  if (!fs::create_directory(tempDir_, ec)) throw IOError(target, "cannot create a file in " + dir.string() + ": " + ec.message());
  tempPath_ = (tempDir_ / t.filename()).string();
}

AtomicWrite::~AtomicWrite() {
  std::error_code ec;
  fs::remove_all(tempDir_, ec);
}

void AtomicWrite::commit() {
  std::error_code ec;
  const fs::path main = fs::path(tempPath_);
  if (!fs::exists(main, ec)) throw IOError(target_, "writer produced no file");
  const fs::path dir = tempDir_.parent_path();
  std::vector<fs::path> files;
  for (auto& entry : fs::directory_iterator(tempDir_, ec)) files.push_back(entry.path());
  // Companion data files first so that a header never points at missing data.
  std::stable_partition(files.begin(), files.end(), [&](const fs::path& p) { return p != main; });
  for (auto& f : files) checkNotProtected((dir / f.filename()).string(), protected_);
  for (auto& f : files) {
    fs::rename(f, dir / f.filename(), ec);
    if (ec) throw IOError(target_, "cannot move written file into place: " + ec.message());
  }
  committed_ = true;
}

// --- VtkErrorCapture ------------------------------------------------------
namespace {
thread_local VtkErrorCapture* activeCapture = nullptr;
bool looksLikeFailure(const std::string& text);

/// Routes VTK's global text output into the active capture of this thread;
/// outside a capture it forwards to VTK's original window.
class CaptureOutputWindow : public vtkOutputWindow {
public:
  static CaptureOutputWindow* New();
  vtkTypeMacro(CaptureOutputWindow, vtkOutputWindow);
  vtkSmartPointer<vtkOutputWindow> original;

  void DisplayText(const char* t) override { forward(t, false); }
  void DisplayErrorText(const char* t) override { forward(t, true); }
  void DisplayWarningText(const char* t) override { forward(t, false); }
  void DisplayGenericWarningText(const char* t) override { forward(t, false); }
  void DisplayDebugText(const char* t) override { forward(t, false); }

private:
  void forward(const char* t, bool isError) {
    if (activeCapture) {
      if (t && (isError || looksLikeFailure(t))) activeCapture->addError(t);
      return;  // other warnings inside a read are dropped: they are not for the console
    }
    if (original && t) {
      if (isError) original->DisplayErrorText(t);
      else original->DisplayText(t);
    }
  }
};
vtkStandardNewMacro(CaptureOutputWindow);

/// VTK readers report some hard failures (premature EOF, size mismatch) as
/// warnings only.
bool looksLikeFailure(const std::string& text) {
  for (const char* word : {"rror", "EOF", "mismatch", "nable to", "annot", "ailed", "orrupt"})
    if (text.find(word) != std::string::npos) return true;
  return false;
}

void installCaptureWindow() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto w = vtkSmartPointer<CaptureOutputWindow>::New();
    w->original = vtkOutputWindow::GetInstance();
    // VTK 9 also prints every error/warning through vtkLogger straight to
    // stderr, which a capture cannot intercept. Turn that stderr channel off
    // and let the output window print instead (outside captures only).
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    w->original->SetDisplayModeToAlways();
    vtkOutputWindow::SetInstance(w);
  });
}

void onVtkEvent(vtkObject*, unsigned long event, void* clientData, void* callData) {
  auto* capture = static_cast<VtkErrorCapture*>(clientData);
  if (!callData) return;
  const char* text = static_cast<const char*>(callData);
  if (event == vtkCommand::ErrorEvent || looksLikeFailure(text)) capture->addError(text);
}
} // namespace

struct VtkErrorCapture::Observers {
  std::vector<std::pair<vtkSmartPointer<vtkObject>, unsigned long>> tags;
  vtkSmartPointer<vtkCallbackCommand> command;
};

VtkErrorCapture::VtkErrorCapture() : observers_(std::make_unique<Observers>()) {
  installCaptureWindow();
  previous_ = activeCapture;
  activeCapture = this;
  observers_->command = vtkSmartPointer<vtkCallbackCommand>::New();
  observers_->command->SetCallback(onVtkEvent);
  observers_->command->SetClientData(this);
}

VtkErrorCapture::~VtkErrorCapture() {
  for (auto& [obj, tag] : observers_->tags) obj->RemoveObserver(tag);
  activeCapture = previous_;
}

void VtkErrorCapture::watch(vtkObject* object) {
  if (!object) return;
  for (unsigned long e : {vtkCommand::ErrorEvent, vtkCommand::WarningEvent})
    observers_->tags.emplace_back(object, object->AddObserver(e, observers_->command));
}

std::string VtkErrorCapture::firstError() const {
  if (errors_.empty()) return {};
  std::string s = errors_.front();
  // VTK prefixes "ERROR: In /path/file.cxx, line N\nvtkClass (0x...): message".
  const size_t close = s.find("): ");
  if (close != std::string::npos) s = s.substr(close + 3);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

} // namespace detail
} // namespace hepatica::io
