# Fault campaigns (docs/cli.md): the engine and the CLI with its shard / merge scripts.
mavrisk_add_test(test_campaign SOURCES test_campaign.cpp LIBS mavrisk_campaign LABELS campaign COST 22)
mavrisk_add_test(test_campaign_cli SOURCES test_campaign_cli.cpp LABELS campaign COST 21)
add_dependencies(test_campaign_cli mavrisk)
