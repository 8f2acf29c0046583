# Doxygen's INPUT_FILTER (docs/api/Doxyfile.in), applied to each header as Doxygen reads it (the
# file itself is unchanged):
# - the header's opening comment describes a group named after the header, and what each
#   top-level namespace block of the header declares goes into that group (`core_autodiff` for stickslip/core/autodiff.hpp), so that the reference has one
#   section per header (docs/api/cpp_<layer>.md, `doxygengroup`) with that header's entities;
#   Doxygen groups a namespace's members only when the group's markers are inside the namespace;
# - explicit instantiation declarations (`extern template ...;`: where a template is compiled, not
#   what it does) become blank lines, so that each function is listed once.
# Line numbers stay the file's: the markers share the lines of the namespaces' braces.
FNR == 1 {
  path = FILENAME
  sub(/^(.*\/)?include\/stickslip\//, "", path)
  sub(/\.hpp$/, "", path)
  group = path
  gsub(/\//, "_", group)
  top = 0
  nested = 0
  outside = 0
  body = 0
  inside = 0
  opening = 1
}
# The header's opening comment (what it computes, the equations, units and references) becomes
# the group's description, over the same lines: its first line names the group
# (`/// @addtogroup core_autodiff stickslip/core/autodiff.hpp`) and its text joins the second's.
opening && /^\/\// {
  text = $0
  sub(/^\/\/ ?/, "", text)
  gsub(/</, "\\<", text)  # plain text: `<class>` is no HTML tag
  if (FNR == 1) { first = text; printf "/// @addtogroup %s stickslip/%s.hpp\n", group, path; next }
  if (FNR == 2) text = first " " text
  print "/// " text
  next
}
opening { opening = 0 }
/^[[:space:]]*extern template/ { inside = 1 }
inside {
  line = $0
  if (line ~ /;/) inside = 0
  print (line ~ /\\[[:space:]]*$/) ? "\\" : ""
  next
}
# `@throws InputError.`: Breathe reads the word after @throws as a C++ type, and a sentence's full
# stop is not part of it.
/@throws [A-Za-z]+Error\./ { gsub(/InputError\./, "InputError"); gsub(/ParameterError\./, "ParameterError") }
# A nested namespace (generic, detail, a tableau's) stays out of the group: the group closes before
# it and opens again after it (inside it, Doxygen would list its members twice, as the group's and
# as the namespace's). Its end is where its braces balance. The markers go right after a brace: a
# line comment after it would swallow them.
nested > 0 {
  line = $0
  tmp = line
  nested += gsub(/\{/, "{", tmp) - gsub(/\}/, "}", tmp)
  if (nested <= 0) {
    nested = 0
    sub(/\}/, "} /** @addtogroup " group " */ /** @{ */", line)
  }
  print line
  next
}
# A class member defined out of its class (`bool Solver<N, B>::factorize(...) {`, `inline Staged&
# Staged::operator+=(...)`) stays out of the group too: it is in the reference with its class.
outside > 0 || (top && outside == 0 && /^[^ \t\/#}]/ && /(^|[ &*])[A-Z][A-Za-z0-9_]*(<[^()]*>)?::(~?[A-Za-z_][A-Za-z0-9_]*|operator[^(]*)\(/) {
  line = $0
  if (outside == 0) { line = "/** @} */ " line; outside = 1; opened = 0 }
  tmp = $0
  n_open = gsub(/\{/, "{", tmp)
  n_close = gsub(/\}/, "}", tmp)
  if (n_open > 0) opened = 1
  body += n_open - n_close
  if ((opened && body <= 0) || (!opened && $0 ~ /;[[:space:]]*$/)) {
    outside = 0
    body = 0
    marker = " /** @addtogroup " group " */ /** @{ */"
    if (line ~ /\/\//) sub(/\/\//, marker " //", line)
    else line = line marker
  }
  print line
  next
}
/^namespace [A-Za-z0-9_:]+ \{/ {
  line = $0
  if (top) {
    nested = 1
    print "/** @} */ " line
    next
  }
  top = 1
  sub(/\{/, "{ /** @addtogroup " group " */ /** @{ */", line)
  print line
  next
}
top && /^\}[[:space:]]*\/\/ namespace/ {
  top = 0
  print "/** @} */ " $0
  next
}
{ print }
