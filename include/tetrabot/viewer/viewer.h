// The 3D replay viewer's pages: self-contained HTML (the three.js viewer
// bundled from web/ at build time and inlined, the replays embedded as JSON),
// which open offline from a file:// URL and make no network request.
//
// Lives in its own library target, tetrabot_viewer (links tetrabot), so that
// what needs npm at build time stays out of the core library and its tests.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tetrabot::viewer {

// A whole page showing one replay, or several side by side on one ground
// (compare). Each text is a replay's JSON (formats::ReplayJson, or a file that
// formats::ParseReplay accepted); the page refuses (with a message in place of
// the view) a replay whose major version its viewer does not know. `title`
// is the page's <title> (HTML-escaped here). Throws std::invalid_argument
// for no replays.
std::string PageHtml(const std::vector<std::string>& replay_json_texts, const std::string& title);

// An HTML fragment to put into the <body> of a larger self-contained page
// (such as a report): a <div id="ELEMENT_ID"> that becomes the viewer, the
// replays as JSON and the inlined viewer script. At most one per page (the
// script looks for one viewer and sets window.tetrabotViewer). The div is
// 70vh high (at least 420 px) unless the page's CSS says otherwise for
// #ELEMENT_ID. Throws std::invalid_argument for no replays or an element_id
// that is not [A-Za-z][A-Za-z0-9_-]*.
std::string EmbedHtml(const std::vector<std::string>& replay_json_texts,
                      const std::string& element_id);

// The JSON text made safe inside <script type="application/json">: every
// '<', '>' and '&' (which valid JSON has only inside strings) written as a
// \u escape, so no "</script>" or "<!--" can end or confuse the element.
std::string EscapeJsonForScript(std::string_view json);

// Text made safe as HTML element content or attribute value.
std::string EscapeHtml(std::string_view text);

// The bundled viewer script (web/src, three.js), as inlined into pages.
std::string_view BundleScript();

}  // namespace tetrabot::viewer
