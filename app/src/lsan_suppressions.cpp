// Under LeakSanitizer (the sanitize preset) the dubravka executable, which the CLI tests run, would
// report allocations that third-party libraries keep and never free: Mesa, LLVM's JIT, GLFW and Xlib
// for the render commands, and sphinxbase's JSGF reader for the kiosk's grammars (its lexer's tokens and
// parse trees, which it does not free; the stacks end inside libsphinxbase, which has no frame pointers,
// so the caller cannot be named). The project's own allocations stay checked.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libsphinxbase\n"
         "leak:libpocketsphinx\n"
         "leak:libEGL_mesa\n"
         "leak:libGLX_mesa\n"
         "leak:libGLdispatch\n"
         "leak:libglapi\n"
         "leak:swrast_dri\n"
         "leak:libgallium\n"
         "leak:libLLVM\n"
         "leak:libdrm\n"
         "leak:libglfw\n"
         "leak:libepoxy\n"
         "leak:libX11\n"
         "leak:libxcb\n";
}
