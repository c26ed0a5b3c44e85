// Linked into the test programs and the CLI of the sanitizer build only (BSPLINE_SANITIZE).
//
// The Vulkan loader unloads the driver and the layers at vkDestroyInstance. Two things follow
// for LeakSanitizer at exit, neither about this project's code:
// - lavapipe keeps process-wide caches behind its own globals; once it is unmapped those
//   globals are gone, and what they held looks leaked. Kept mapped, it is reachable again.
// - Khronos' validation layer (Debian 12, 1.3.239) leaves cycles of its own state tracking
//   behind when its instance is destroyed; those are reported even while it is mapped, and
//   the one suppression below, naming only the layer's module, covers them. Mapped, the
//   report can name the module; unmapped, no suppression could match.
// So no module is ever unmapped here: dlclose below (exported from the program, so that the
// loader's calls bind to it) keeps every module loaded. Unlike loading the driver and the layer
// before main, it costs nothing in a process that never opens Vulkan (most of the CLI's runs;
// loading lavapipe's LLVM took 0.3 s a process under the sanitizers).
// The suppression matches any leak with a frame inside the layer, so memory of the driver's
// that was allocated through the layer is not reported here; a Vulkan object the project
// fails to destroy is still caught, by the validation layer itself (the tests fail on its
// messages). Every other leak is reported.

extern "C" int dlclose(void*) { return 0; }  // the module stays mapped; "success"

extern "C" const char* __lsan_default_suppressions() { return "leak:libVkLayer_khronos_validation.so\n"; }
