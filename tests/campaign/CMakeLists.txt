# Fault campaigns (issue 13): the engine and the CLI with its shard / merge scripts.
mavrisk_add_test(test_campaign SOURCES test_campaign.cpp LIBS mavrisk_campaign LABELS campaign)
mavrisk_add_test(test_campaign_cli SOURCES test_campaign_cli.cpp LABELS campaign)
add_dependencies(test_campaign_cli mavrisk)
