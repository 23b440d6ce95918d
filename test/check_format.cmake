# Fails if any C++ file under include/ src/ apps/ test/ bench/ fuzz/ python/ differs from clang-format's output.
file(GLOB_RECURSE files
  "${SOURCE_DIR}/include/*.h" "${SOURCE_DIR}/src/*.h" "${SOURCE_DIR}/src/*.cc"
  "${SOURCE_DIR}/apps/*.h" "${SOURCE_DIR}/apps/*.cc" "${SOURCE_DIR}/test/*.h"
  "${SOURCE_DIR}/test/*.cc" "${SOURCE_DIR}/bench/*.cc" "${SOURCE_DIR}/fuzz/*.h"
  "${SOURCE_DIR}/fuzz/*.cc" "${SOURCE_DIR}/python/*.cc")
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror ${files}
  RESULT_VARIABLE result ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "clang-format: these files need formatting "
                      "(run scripts/format):\n${output}")
endif()
