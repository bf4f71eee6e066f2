# cmake -DINPUT=index.html -DOUTPUT=page.cpp -P embed_page.cmake
# Writes a C++ source defining xhmap::foxglove::PageHtml(): the page's bytes.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" length)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
string(REGEX REPLACE "(('\\\\x[0-9a-f][0-9a-f]',){32})" "\\1\n    " bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp"
  "// Generated from clients/foxglove/page/index.html by embed_page.cmake; do not edit.\n"
  "#include \"clients/foxglove/page.h\"\n\n"
  "namespace xhmap::foxglove {\n\n"
  "const std::string& PageHtml() {\n"
  "  static const char bytes[] = {\n    ${bytes}};\n"
  "  static const std::string page(bytes, sizeof bytes);\n"
  "  return page;\n"
  "}\n\n"
  "}  // namespace xhmap::foxglove\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
