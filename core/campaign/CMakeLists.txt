# Fault campaigns (docs/cli.md, docs/findings.md): many plan flights with faults injected, on a thread pool. The sources
# are compiled into mavrisk_core (a project stores its campaign result and is parsed with it); this
# target stays as the name the campaign's users link.
add_library(mavrisk_campaign INTERFACE)
target_link_libraries(mavrisk_campaign INTERFACE mavrisk_core mavrisk_options)
