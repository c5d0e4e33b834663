// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <span>
#include <string>
#include <vector>

#include "robstride/cli_docs/cli_docs.hpp"

namespace robstride::cli_docs {

namespace {

// Text for roff: backslashes and hyphens escaped, no line that starts as a request.
std::string roff(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool line_start = true;
  for (const char ch : text) {
    if (line_start && (ch == '.' || ch == '\'')) {
      out += "\\&";
    }
    if (ch == '\\') {
      out += "\\e";
    } else if (ch == '-') {
      out += "\\-";
    } else {
      out += ch;
    }
    line_start = ch == '\n';
  }
  return out;
}

std::string upper(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return out;
}

std::string option_entry(const CLI::Option& option) {
  std::vector<std::string> names;
  for (const auto& s : option.get_snames()) {
    names.push_back(fmt::format(R"(\fB\-{}\fR)", roff(s)));
  }
  for (const auto& l : option.get_lnames()) {
    names.push_back(fmt::format(R"(\fB\-\-{}\fR)", roff(l)));
  }
  std::string head =
      names.empty() ? "\\fI" + roff(option.get_name(true)) + "\\fR" : fmt::format("{}", fmt::join(names, ", "));
  const std::string type = option.get_type_name();
  if (!names.empty() && option.get_type_size() != 0 && !type.empty()) {
    head += " \\fI" + roff(type) + "\\fR";
  }
  std::string body = roff(option.get_description());
  if (!option.get_default_str().empty()) {
    body += fmt::format(" (default: {})", roff(option.get_default_str()));
  }
  if (option.get_required()) {
    body += " Required.";
  }
  return fmt::format(".TP\n{}\n{}\n", head, body);
}

std::string options_of(const CLI::App& app) {
  std::string out;
  for (const CLI::Option* option : app.get_options()) {
    if (option == app.get_help_ptr() || option == app.get_help_all_ptr() || option->get_group().empty()) {
      continue;
    }
    out += option_entry(*option);
  }
  return out;
}

void commands_of(const CLI::App& app, const std::string& path, std::string& out) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
    const std::string name = path.empty() ? sub->get_name() : path + " " + sub->get_name();
    if (sub->get_subcommands([](const CLI::App*) { return true; }).empty()) {
      out += fmt::format(".SS \"{}\"\n{}\n", roff(name), roff(sub->get_description()));
      out += options_of(*sub);
    } else {
      commands_of(*sub, name, out);
    }
  }
}

// A list of tagged paragraphs, the term in `font` (B bold, I italic) as one quoted argument.
std::string entries(std::span<const ManPageEntry> list, char font) {
  std::string out;
  for (const ManPageEntry& entry : list) {
    std::string term;
    for (const char ch : roff(entry.term)) {
      term += ch == '"' ? std::string(R"(\(dq)") : std::string(1, ch);
    }
    out += fmt::format(".TP\n.{} \"{}\"\n{}\n", font, term, roff(entry.text));
  }
  return out;
}

}  // namespace

std::string man_page(const CLI::App& app, std::string_view name, int section, std::string_view version,
                     const ManPageText& text) {
  std::string out =
      fmt::format(".TH {} {} \"\" \"{} {}\" \"robstrided\"\n", roff(upper(name)), section, roff(name), roff(version));
  out += fmt::format(".SH NAME\n{} \\- {}\n", roff(name), roff(text.summary));
  const bool has_commands = !app.get_subcommands([](const CLI::App*) { return true; }).empty();
  out += fmt::format(".SH SYNOPSIS\n.B {}\n[\\fIOPTIONS\\fR]{}\n", roff(name),
                     has_commands ? R"( \fICOMMAND\fR [\fIARGUMENTS\fR])" : "");
  out += fmt::format(".SH DESCRIPTION\n{}\n", roff(app.get_description()));
  if (!text.description.empty()) {
    out += fmt::format(".PP\n{}\n", roff(text.description));
  }
  out += ".SH OPTIONS\n" + options_of(app);
  if (has_commands) {
    out += ".SH COMMANDS\n";
    commands_of(app, "", out);
  }
  if (!app.get_footer().empty()) {
    out += fmt::format(".SH EXIT STATUS\n{}\n", roff(app.get_footer()));
  }
  if (!text.files.empty()) {
    out += ".SH FILES\n" + entries(text.files, 'I');
  }
  if (!text.examples.empty()) {
    out += ".SH EXAMPLES\n" + entries(text.examples, 'B');
  }
  if (!text.see_also.empty()) {
    out += fmt::format(".SH SEE ALSO\n{}\n", roff(text.see_also));
  }
  return out;
}

void add_man_page_flag(CLI::App& app, std::string_view name, int section, std::string_view version,
                       const ManPageText& text) {
  app.add_flag_callback(
         "--man-page",
         [&app, name, section, version, &text] {
           throw CLI::CallForVersion(man_page(app, name, section, version, text), 0);
         },
         "Print the manual page (roff) and exit")
      ->group("");
}

}  // namespace robstride::cli_docs
