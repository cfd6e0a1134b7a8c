# bad: a file of comments
# nothing here
# at all
