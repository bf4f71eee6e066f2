// Run-time defaults of the sanitized build (-DXHMAP_SANITIZE=...), linked
// into every executable. The sanitizer runtimes call the *_default_options
// functions before main; the ASAN_OPTIONS, LSAN_OPTIONS and UBSAN_OPTIONS
// environment variables are read after them and win.

#define XHMAP_SYMBOLIZER_OPTION "external_symbolizer_path=" XHMAP_LLVM_SYMBOLIZER

extern "C" {

// new_delete_type_mismatch=0: Fast DDS 2.9 deletes its statistics writer
// (StatisticsWriterImpl, 88 bytes) through a 56-byte base in
// RTPSWriter::~RTPSWriter(), inside libfastrtps, whenever a writer is
// deleted. ASan cannot suppress a report by library, so the check is off.
const char* __asan_default_options() {
  return "new_delete_type_mismatch=0:" XHMAP_SYMBOLIZER_OPTION;
}

// Leaks inside libraries we do not build are suppressed by name, one
// commented entry each; a leak in project code still fails.
const char* __lsan_default_options() {
  return "suppressions=" XHMAP_LSAN_SUPPRESSIONS ":print_suppressions=0";
}

const char* __ubsan_default_options() { return "print_stacktrace=1:" XHMAP_SYMBOLIZER_OPTION; }

// Shared objects stay loaded until exit. Once one is unloaded, LeakSanitizer
// no longer sees the memory its globals point to, so everything its
// constructors allocated is reported as leaked, and reports cannot name
// its code (nor be suppressed by name). The camera's media module and
// libgphoto2's port drivers, loaded by OpenCV, are unloaded that way.
int dlclose(void* /*handle*/) { return 0; }

}  // extern "C"
