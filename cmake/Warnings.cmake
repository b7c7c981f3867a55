# Warnings for the project's own targets (dependencies come in as SYSTEM includes).
function(mtpsim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough
                                           # GCC 12 reports std::string concatenation falsely (PR 105651)
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()
