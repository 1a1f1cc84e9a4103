// What cmake/ViewerAssets.cmake embeds at build time (viewer_assets.cpp in the build directory).
#pragma once

namespace pmtok::viewer {

extern const bool kHaveThree;                                                    // three.js was found at configure time
extern const char* const kPage;                                                  // src/viewer/page.html
extern const char *const kThreeCore, *const kThreeModule, *const kThreeLicense;  // "" without three.js

}  // namespace pmtok::viewer
