#pragma once
// The first GDAL failure during one write. A full disk makes a driver fail on one write
// (GTiff "_tiffWriteProc:File too large", SQLite "disk I/O error") and then report follow-on
// failures ("Error fetching directory count", "no such table"); the last error, which the
// messages used alone, then hides the cause (tests/cli/full_disk.sh). While one of these is in
// scope, GDAL failures are collected instead of printed (the caller's exception carries them);
// warnings are printed as before.
#include <cpl_error.h>

#include <string>
#include <string_view>

namespace runout::io {

class GdalFirstError {
 public:
  GdalFirstError() : outer_(active_) {
    CPLPushErrorHandlerEx(&handle, this);
    active_ = this;
  }
  ~GdalFirstError() {
    CPLPopErrorHandler();
    active_ = outer_;
  }
  GdalFirstError(const GdalFirstError&) = delete;
  GdalFirstError& operator=(const GdalFirstError&) = delete;

  /// "; first GDAL error: MSG" when a failure was reported and `shown` does not already
  /// contain it; else "".
  [[nodiscard]] std::string note(std::string_view shown) const {
    if (first_.empty() || shown.find(first_) != std::string_view::npos) return {};
    return "; first GDAL error: " + first_;
  }
  /// A failure was reported since construction. Some drivers (COG over GTiff) report a
  /// failed write and still return a dataset: this is how such a write is known to be bad.
  [[nodiscard]] bool failed() const { return !first_.empty(); }
  [[nodiscard]] const std::string& first() const { return first_; }
  /// note() of the innermost collector in scope on this thread; "" when there is none.
  [[nodiscard]] static std::string active_note(std::string_view shown) {
    return active_ ? active_->note(shown) : std::string();
  }

 private:
  static void CPL_STDCALL handle(CPLErr e, CPLErrorNum n, const char* msg) {
    auto* self = static_cast<GdalFirstError*>(CPLGetErrorHandlerUserData());
    if (e >= CE_Failure) {
      if (self && self->first_.empty()) self->first_ = msg && *msg ? msg : "(no message)";
      return;
    }
    CPLDefaultErrorHandler(e, n, msg);
  }
  std::string first_;
  GdalFirstError* outer_;
  static inline thread_local GdalFirstError* active_ = nullptr;
};

}  // namespace runout::io
