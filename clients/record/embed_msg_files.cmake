# cmake -DOUTPUT=file.cpp -DFILES="a.msg|b.msg" -P embed_msg_files.cmake
# Writes a C++ source defining xhmap::record::BuiltInMessageTexts(): each
# .msg file's text under its ROS name "pkg/Type" (the package is the folder
# above the file, or above its msg/ folder).
set(body "")
string(REPLACE "|" ";" files "${FILES}")
foreach(file IN LISTS files)
  get_filename_component(type "${file}" NAME_WE)
  get_filename_component(dir "${file}" DIRECTORY)
  get_filename_component(package "${dir}" NAME)
  if(package STREQUAL "msg")
    get_filename_component(dir "${dir}" DIRECTORY)
    get_filename_component(package "${dir}" NAME)
  endif()
  file(READ "${file}" text)
  string(APPEND body "      {\"${package}/${type}\", R\"xhmapmsg(${text})xhmapmsg\"},\n")
endforeach()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from the .msg files by embed_msg_files.cmake; do not edit.\n"
  "#include \"clients/record/message_texts.h\"\n\n"
  "namespace xhmap::record {\n\n"
  "const std::map<std::string, std::string>& BuiltInMessageTexts() {\n"
  "  static const std::map<std::string, std::string> texts = {\n"
  "${body}"
  "  };\n"
  "  return texts;\n"
  "}\n\n"
  "}  // namespace xhmap::record\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
