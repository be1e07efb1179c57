// Files compiled into the binary at build time (service/cmake/embed.cmake), so it needs nothing beside it.
#pragma once

#include <string_view>

namespace cyclo::service::assets {

extern const std::string_view openapi_yaml;  ///< api/openapi.yaml
extern const std::string_view index_html;    ///< service/web/index.html
extern const std::string_view app_js;        ///< service/web/app.js
extern const std::string_view common_js;     ///< service/web/common.js (shared by both pages)
extern const std::string_view style_css;     ///< service/web/style.css
extern const std::string_view campaigns_html;  ///< service/web/campaigns.html
extern const std::string_view campaigns_js;    ///< service/web/campaigns.js

}  // namespace cyclo::service::assets
