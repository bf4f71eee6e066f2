#ifndef XHMAP_FOXGLOVE_PAGE_H_
#define XHMAP_FOXGLOVE_PAGE_H_

#include <string>

namespace xhmap::foxglove {

// The live view (clients/foxglove/page/index.html, built into the program).
const std::string& PageHtml();

}  // namespace xhmap::foxglove

#endif  // XHMAP_FOXGLOVE_PAGE_H_
