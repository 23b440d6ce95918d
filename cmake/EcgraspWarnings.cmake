# Warning flags shared by every ecgrasp target.
function(ecgrasp_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wconversion -Wno-sign-conversion)
  if(ECGRASP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
