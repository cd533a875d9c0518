// The registered contact strategies, one line each:
// WORKBENCH_CONTACT_STRATEGY(Name) names the factory
// std::unique_ptr<const ContactStrategy> MakeNameStrategy() that the
// strategy's own file (workbench/contact/*_strategy.cc, compiled by glob)
// defines. Adding a strategy: its file and one line here.
// Included twice by contact_strategy.cc (declarations, then the registry, in
// this order: the order of ContactStrategyNames()); no include guard.
WORKBENCH_CONTACT_STRATEGY(Strict)
WORKBENCH_CONTACT_STRATEGY(Relaxed)
WORKBENCH_CONTACT_STRATEGY(Penalty)
WORKBENCH_CONTACT_STRATEGY(Elastic)
WORKBENCH_CONTACT_STRATEGY(ElasticRelaxed)
WORKBENCH_CONTACT_STRATEGY(Scheduled)
WORKBENCH_CONTACT_STRATEGY(ScheduledElastic)
