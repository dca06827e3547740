# Fault campaigns (docs/cli.md): the engine and the CLI with its shard / merge scripts.
mavrisk_add_test(test_campaign SOURCES test_campaign.cpp LIBS mavrisk_campaign LABELS campaign COST 22)
mavrisk_add_test(test_campaign_cli SOURCES test_campaign_cli.cpp LABELS campaign COST 21)
add_dependencies(test_campaign_cli mavrisk)
# The shard scripts through a real single-node Slurm cluster (started and stopped by the test). The
# release tree only: it runs the same CLI the cluster would, and a sanitizer build adds nothing here.
if(NOT MAVRISK_SANITIZE)
  mavrisk_add_test(test_campaign_slurm SOURCES test_campaign_slurm.cpp LABELS campaign COST 40)
  add_dependencies(test_campaign_slurm mavrisk)
endif()
